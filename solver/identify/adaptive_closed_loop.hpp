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

// The lap-2 pipeline in the simulator: laps on the nominal line with the nominal car (driven at
// kLearningGripScale of the believed grip) until their
// log determines the car (one lap, when it corners near the grip limit and accelerates at full
// throttle; a slow lap from rest on a short track may not), the LTO re-solved for the
// identified car, and the remaining laps on the new line with the identified car in the
// controller, from where the learning laps ended (the plant runs on: same car, same place and
// speed).
// The learning laps are driven below the grip the controller believes the car has (this factor on
// MpcOptions::grip_scale), as a trackdrive's first, logged lap is: a car with less grip than its
// file must not leave the track before anything has been learnt. With the car model at both
// levels and the full plant at 10% less grip, lap 1 from rest at the full belief left the
// corridor on 5 of 6 tracks; at 0.9 the six laps (and the 15%-heavier car's) stayed on, and the
// fit still found D within 1.5% and the mass within 2% (docs/identify.md).
inline constexpr double kLearningGripScale = 0.9;

struct AdaptiveRun {
  SimResult learning_laps;  // on the nominal line, the log the car is identified from
  std::optional<VehicleIdentification> identification;
  // Why the log of the learning laps did not determine the car (the last attempt's reason);
  // empty when it did.
  std::string identification_error;
  std::optional<LtoResult> replanned;  // the identified car's line
  double replan_wall_s = 0.0;          // identification + LTO, wall time
  SimResult adapted_laps;              // the laps after the learning ones, on the new line
  // Both runs as one: the laps in order, the logs joined (the second's times shifted), the
  // status of the last run that was driven.
  SimResult combined;

  int learningLapCount() const { return static_cast<int>(learning_laps.lap_times_s.size()); }
};

// options.sim.laps is the total (at least 2: one to learn, one to drive). The identification is
// tried after each learning lap on the log of all of them. When a lap does not complete or the
// LTO does not solve, the run stops there and `combined` says why; when no lap's log determines
// the car, every lap is driven on the nominal line and `combined` completes, saying so.
// `identification` sets how sure the fit must be (its model is always the controller's).
AdaptiveRun runAdaptiveClosedLoop(const Track& track, const VehicleParams& vehicle,
                                  const RaceLine& line, const ClosedLoopOptions& options,
                                  const LtoOptions& lto_options,
                                  const SimProgressCallback& progress = {},
                                  IdentificationOptions identification = {});

}  // namespace pitwall
