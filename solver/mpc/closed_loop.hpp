#pragma once

#include <optional>

#include "solver/mpc/mpc_options.hpp"
#include "solver/raceline/race_line.hpp"
#include "solver/sim/sim_options.hpp"
#include "solver/sim/sim_result.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// How to race a race line in the simulator: which reference MPC-Curv follows, how the car
// starts, and the controller's and simulator's own options.
struct ClosedLoopOptions {
  bool centerline_reference = false;  // else the race line itself (paper's controllers 2, 3)
  bool flying_start = true;           // on the race line's first point at its speed; else rest
  MpcOptions mpc;
  SimOptions sim;  // sim.plant: which plant (model | full)
  // The car the plant simulates when it is not the controller's (model mismatch); else the
  // controller's vehicle.
  std::optional<VehicleParams> plant_vehicle;
  // With flying_start: start from this state (where an earlier run ended) instead of the
  // line's first point at its speed.
  std::optional<CarState> start_state;
};

class MpcCurv;

// What the controller's grip observer learnt (nullopt without one): what runClosedLoop reports,
// and mpc-curv at the end of a run.
std::optional<SimResult::LearntGrip> learntGripOf(const MpcCurv& mpc);

// MPC-Curv on the simulator along `line`: the one place that sets this up, for `pitwall sim`,
// sim jobs of the service and `pitwall regress`. The controller plans with `vehicle`; the plant
// simulates options.plant_vehicle if set, else `vehicle` too.
SimResult runClosedLoop(const Track& track, const VehicleParams& vehicle, const RaceLine& line,
                        const ClosedLoopOptions& options, const SimProgressCallback& progress = {});

}  // namespace pitwall
