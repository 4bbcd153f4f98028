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

// "lap 3" or "laps 3-5".
std::string lapRange(int first, int last) {
  if (first == last) return "lap " + std::to_string(first);
  return "laps " + std::to_string(first) + "-" + std::to_string(last);
}

// The callback of a run that continues `before`: times and laps counted from the start of the
// whole run.
SimProgressCallback continuing(const SimProgressCallback& progress, const SimResult& before) {
  if (!progress) return {};
  const double t_offset = before.sim_time_s;
  const int laps_before = static_cast<int>(before.lap_times_s.size());
  const double last_lap = before.lap_times_s.empty() ? 0.0 : before.lap_times_s.back();
  return [progress, t_offset, laps_before, last_lap](const SimProgress& p) {
    SimProgress q = p;
    q.sim_time_s += t_offset;
    q.laps_completed += laps_before;
    if (p.laps_completed == 0) q.last_lap_s = last_lap;
    return progress(q);
  };
}

// `laps` more laps after `before`, from where it ended, with `controller` planning on `line`.
SimResult drivenOn(const Track& track, const VehicleParams& controller, const RaceLine& line,
                   const ClosedLoopOptions& options, const VehicleParams& file_car,
                   const SimResult& before, int laps, const SimProgressCallback& progress) {
  ClosedLoopOptions next = options;
  next.sim.laps = laps;
  next.sim.max_time_s = std::max(options.sim.max_time_s - before.sim_time_s, 1.0);
  next.flying_start = true;
  next.start_state = before.final_state;
  // The plant is the car it was: the file's, or the one the run was told to simulate.
  next.plant_vehicle = options.plant_vehicle ? *options.plant_vehicle : file_car;
  return runClosedLoop(track, controller, line, next, continuing(progress, before));
}

}  // namespace

AdaptiveRun runAdaptiveClosedLoop(const Track& track, const VehicleParams& vehicle,
                                  const RaceLine& line, const ClosedLoopOptions& options,
                                  const LtoOptions& lto_options,
                                  const SimProgressCallback& progress,
                                  IdentificationOptions identification) {
  if (options.sim.laps < 2) {
    throw std::invalid_argument(
        "an adaptive run needs at least 2 laps: one to identify the car "
        "on, one to drive on its new line");
  }
  AdaptiveRun run;
  ClosedLoopOptions learning_options = options;
  learning_options.mpc.grip_scale *= kLearningGripScale;
  ClosedLoopOptions first = learning_options;
  first.sim.laps = 1;
  run.learning_laps = runClosedLoop(track, vehicle, line, first, progress);

  using Clock = std::chrono::steady_clock;
  // The fit takes the equations the LTO and the controller plan with: what the re-plan needs
  // are the values that make *those* equations reproduce the lap. With the paper's model they
  // are effective values (D carries the aero downforce the model lacks, the mass the wheels'
  // inertia). The car model's values are the car's physical ones, and with the paper's model
  // they plan a line slower than the car can drive: on FSG with 10% less grip, the car model's
  // D (1.42) gave 21.05 s laps where the nominal line gave 20.36 s (docs/identify.md).
  identification.model = options.mpc.model;
  Clock::time_point replan_start;
  for (;;) {
    if (run.learning_laps.status != SimStatus::Completed) {
      run.combined = run.learning_laps;
      return run;
    }
    replan_start = Clock::now();
    try {
      run.identification =
          identifyVehicle(vehicle, motionSamples(run.learning_laps.log), identification);
      run.identification_error.clear();
      break;
    } catch (const IdentificationError& e) {
      run.identification_error = e.what();
    }
    const int driven = run.learningLapCount();
    if (driven >= options.sim.laps) {
      run.combined = run.learning_laps;
      run.combined.message = "all " + std::to_string(driven) +
                             " laps on the given line: their log did not identify the car (" +
                             run.identification_error + ")";
      return run;
    }
    run.learning_laps = joined(
        run.learning_laps,
        drivenOn(track, vehicle, line, learning_options, vehicle, run.learning_laps, 1, progress));
  }

  LtoOptions lto = lto_options;
  lto.model = options.mpc.model;
  if (lto.nodes == 0) lto.nodes = defaultLtoNodes(track, lto.scheme);
  run.replanned = solveLto(track, run.identification->vehicle, lto);
  run.replan_wall_s = std::chrono::duration<double>(Clock::now() - replan_start).count();
  const int learning = run.learningLapCount();
  run.combined = run.learning_laps;
  if (!run.replanned->solved()) {
    run.combined.status = SimStatus::SolverFailed;
    run.combined.message = "the identified car's LTO did not solve: " + run.replanned->message;
    return run;
  }
  if (learning >= options.sim.laps) {
    run.combined.message = std::to_string(learning) +
                           " laps completed on the given line; the car "
                           "was identified after the last, with no lap left for its line";
    return run;
  }
  run.adapted_laps =
      drivenOn(track, run.identification->vehicle, raceLineFromResult(*run.replanned), options,
               vehicle, run.learning_laps, options.sim.laps - learning, progress);
  run.combined = joined(run.learning_laps, run.adapted_laps);
  if (run.combined.status == SimStatus::Completed) {
    const int laps = static_cast<int>(run.combined.lap_times_s.size());
    run.combined.message = std::to_string(laps) + " laps completed (" + lapRange(1, learning) +
                           " on the given line, " + lapRange(learning + 1, laps) +
                           " on the identified car's)";
  }
  return run;
}

}  // namespace pitwall
