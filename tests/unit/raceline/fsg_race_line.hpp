#pragma once

// A solved LTO race line on FSG, shared by the race-line tests (one Ipopt solve per test binary).
#include <string>

#include "solver/lto/lto_solver.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall::test {

inline const Track& fsgTrack() {
  static const Track track = Track::fromSource(
      loadTrackFile(std::string(PITWALL_DATA_DIR) + "/tracks/amz_fssim/FSG.yaml"));
  return track;
}

// 200 nodes keep the solve to a few seconds; the tests need a solved line, not the best one.
inline const LtoResult& fsgLto() {
  static const LtoResult result = [] {
    LtoOptions options;
    options.nodes = 200;
    return solveLto(fsgTrack(), defaultVehicle(), options);
  }();
  return result;
}

}  // namespace pitwall::test
