#pragma once

#include <optional>
#include <string>

#include "solver/identify/vehicle_identification.hpp"
#include "solver/lto/lto_options.hpp"
#include "solver/lto/lto_result.hpp"
#include "solver/mpc/closed_loop.hpp"
#include "solver/raceline/race_line.hpp"
#include "solver/sim/sim_result.hpp"
#include "solver/track/track.hpp"

namespace pitwall {

// The lap-2 pipeline in the simulator: lap 1 on the nominal line with the nominal car, the
// car identified from that lap's log, the LTO re-solved for the identified car, and the
// remaining laps on the new line with the identified car in the controller, from where lap 1
// ended (the plant runs on: same car, same place and speed).
struct AdaptiveRun {
  SimResult identification_lap;  // lap 1, nominal
  std::optional<VehicleIdentification> identification;
  std::string identification_error;    // why there is none (the log did not determine it)
  std::optional<LtoResult> replanned;  // the identified car's line
  double replan_wall_s = 0.0;          // identification + LTO, wall time
  SimResult adapted_laps;              // laps 2.. on the new line
  // Both runs as one: the laps in order, the logs joined (the second's times shifted), the
  // status of the last run that was driven.
  SimResult combined;
};

// options.sim.laps is the total (at least 2: one to learn, one to drive). When lap 1 does not
// complete, or the log does not determine the car, or the LTO does not solve, the run stops
// there and `combined` says why.
AdaptiveRun runAdaptiveClosedLoop(const Track& track, const VehicleParams& vehicle,
                                  const RaceLine& line, const ClosedLoopOptions& options,
                                  const LtoOptions& lto_options,
                                  const SimProgressCallback& progress = {});

}  // namespace pitwall
