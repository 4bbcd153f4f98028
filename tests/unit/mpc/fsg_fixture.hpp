#pragma once

// FSG, the default car and a 300-node LTO race line, solved once per test binary (about 1 s).
#include <string>
#include <utility>

#include "solver/lto/lto_solver.hpp"
#include "solver/mpc/closed_loop.hpp"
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
  FsgSetup() : FsgSetup(defaultVehicle()) {}
  explicit FsgSetup(VehicleParams car) : vehicle(std::move(car)) {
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

// What `pitwall sim` and a sim job run by default (runClosedLoop, as they do): the full plant
// (lags, dead time, load transfer, combined slip), its delay compensation, and the corridor of
// the vehicle file, for one lap.
inline ClosedLoopOptions fullPlantLap(ActuatorInput actuator, double max_time_s) {
  ClosedLoopOptions o;
  o.mpc = withCarSettings(o.mpc);
  o.mpc.actuator = actuator;
  o.sim.plant = PlantKind::Full;
  o.sim.actuator = actuator;
  o.sim.laps = 1;
  o.sim.max_time_s = max_time_s;
  return o;
}

}  // namespace pitwall::test
