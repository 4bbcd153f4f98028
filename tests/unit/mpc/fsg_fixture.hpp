#pragma once

// FSG, the default car and a 300-node LTO race line, solved once per test binary (about 1 s).
#include <string>

#include "solver/lto/lto_solver.hpp"
#include "solver/raceline/race_line.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall::test {

struct FsgSetup {
  Track track = Track::fromSource(
      loadTrackFile(std::string(PITWALL_DATA_DIR) + "/tracks/amz_fssim/FSG.yaml"));
  VehicleParams vehicle = defaultVehicle();
  LtoResult lto;
  RaceLine line;
  FsgSetup() {
    LtoOptions o;
    o.nodes = 300;
    lto = solveLto(track, vehicle, o);
    line = raceLineFromResult(lto);
  }
};

inline const FsgSetup& fsg() {
  static const FsgSetup setup;
  return setup;
}

}  // namespace pitwall::test
