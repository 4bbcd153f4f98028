#include "solver/identify/adaptive_closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

#include "solver/identify/motion_samples.hpp"
#include "solver/lto/lto_solver.hpp"

namespace pitwall {
namespace {

// `later` appended to `earlier` as one run: laps in order, the log's times continued.
SimResult joined(const SimResult& earlier, const SimResult& later) {
  SimResult all = later;
  all.lap_times_s = earlier.lap_times_s;
  all.lap_times_s.insert(all.lap_times_s.end(), later.lap_times_s.begin(), later.lap_times_s.end());
  all.log = earlier.log;
  for (SimLogRow row : later.log) {
    row.time += earlier.sim_time_s;
    all.log.push_back(row);
  }
  all.steps = earlier.steps + later.steps;
  all.sim_time_s = earlier.sim_time_s + later.sim_time_s;
  all.wall_time_s = earlier.wall_time_s + later.wall_time_s;
  all.max_track_violation_m = std::max(earlier.max_track_violation_m, later.max_track_violation_m);
  if (!all.off_track && earlier.off_track) all.off_track = earlier.off_track;
  if (all.off_track && later.off_track) all.off_track->time += earlier.sim_time_s;
  return all;
}

}  // namespace

AdaptiveRun runAdaptiveClosedLoop(const Track& track, const VehicleParams& vehicle,
                                  const RaceLine& line, const ClosedLoopOptions& options,
                                  const LtoOptions& lto_options,
                                  const SimProgressCallback& progress) {
  if (options.sim.laps < 2) {
    throw std::invalid_argument(
        "an adaptive run needs at least 2 laps: one to identify the car "
        "on, one to drive on its new line");
  }
  AdaptiveRun run;
  ClosedLoopOptions first = options;
  first.sim.laps = 1;
  run.identification_lap = runClosedLoop(track, vehicle, line, first, progress);
  run.combined = run.identification_lap;
  if (run.identification_lap.status != SimStatus::Completed) return run;

  using Clock = std::chrono::steady_clock;
  const Clock::time_point replan_start = Clock::now();
  // The fit takes the equations the LTO and the controller plan with: what the re-plan needs
  // are the values that make *those* equations reproduce the lap. With the paper's model they
  // are effective values (D carries the aero downforce the model lacks, the mass the wheels'
  // inertia). The car model's values are the car's physical ones, and with the paper's model
  // they plan a line slower than the car can drive: on FSG with 10% less grip, the car model's
  // D (1.42) gave 21.05 s laps where the nominal line gave 20.36 s (docs/identify.md).
  IdentificationOptions id_options;
  id_options.model = options.mpc.model;
  try {
    run.identification =
        identifyVehicle(vehicle, motionSamples(run.identification_lap.log), id_options);
  } catch (const IdentificationError& e) {
    run.identification_error = e.what();
    run.combined.status = SimStatus::SolverFailed;
    run.combined.message = std::string("identification after lap 1: ") + e.what();
    return run;
  }
  LtoOptions lto = lto_options;
  lto.model = options.mpc.model;
  if (lto.nodes == 0) lto.nodes = defaultLtoNodes(track, lto.scheme);
  run.replanned = solveLto(track, run.identification->vehicle, lto);
  run.replan_wall_s = std::chrono::duration<double>(Clock::now() - replan_start).count();
  if (!run.replanned->solved()) {
    run.combined.status = SimStatus::SolverFailed;
    run.combined.message = "the identified car's LTO did not solve: " + run.replanned->message;
    return run;
  }

  ClosedLoopOptions rest = options;
  rest.sim.laps = options.sim.laps - 1;
  rest.sim.max_time_s = std::max(options.sim.max_time_s - run.identification_lap.sim_time_s, 1.0);
  rest.flying_start = true;
  rest.start_state = run.identification_lap.final_state;
  // The plant is the car it was: the file's, or the one the run was told to simulate.
  rest.plant_vehicle = options.plant_vehicle ? *options.plant_vehicle : vehicle;
  const double t_offset = run.identification_lap.sim_time_s;
  SimProgressCallback shifted;
  if (progress) {
    shifted = [&](const SimProgress& p) {
      SimProgress q = p;
      q.sim_time_s += t_offset;
      q.laps_completed += 1;
      if (p.laps_completed == 0) q.last_lap_s = run.identification_lap.lap_times_s.back();
      return progress(q);
    };
  }
  run.adapted_laps = runClosedLoop(track, run.identification->vehicle,
                                   raceLineFromResult(*run.replanned), rest, shifted);
  run.combined = joined(run.identification_lap, run.adapted_laps);
  if (run.combined.status == SimStatus::Completed) {
    run.combined.message = std::to_string(run.combined.lap_times_s.size()) +
                           " laps completed (lap 1 on the given line, the others on the "
                           "identified car's)";
  }
  return run;
}

}  // namespace pitwall
