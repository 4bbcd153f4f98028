#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "clients/cli/command_line.hpp"
#include "clients/cli/commands.hpp"
#include "clients/cli/input_error.hpp"
#include "clients/cli/job_progress.hpp"
#include "clients/cli/result_summary.hpp"
#include "solver/identify/adaptive_closed_loop.hpp"
#include "solver/identify/identification_json.hpp"
#include "solver/lto/race_line_export.hpp"
#include "solver/mpc/closed_loop.hpp"
#include "solver/mpc/inputs_in_flight.hpp"
#include "solver/mpc/qp_kernel.hpp"
#include "solver/raceline/race_line_error.hpp"
#include "solver/raceline/race_line_file.hpp"
#include "solver/sim/actuator_input.hpp"
#include "solver/sim/plant_kind.hpp"
#include "solver/sim/sim_report.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_source.hpp"
#include "solver/vehicle/corridor.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/model_kind.hpp"
#include "solver/vehicle/vehicle_json.hpp"

namespace pitwall::cli {
namespace {

// What --adapt learnt on the laps on the given line and the line it drove on afterwards.
nlohmann::json adaptSummaryJson(const AdaptiveRun& run) {
  const std::vector<double>& learning = run.learning_laps.lap_times_s;
  nlohmann::json out = {
      {"identification_lap_s", learning.empty() ? nlohmann::json() : nlohmann::json(learning[0])},
      {"learning_laps", run.learningLapCount()},
      {"replan_wall_s", run.replan_wall_s}};
  out["identification"] =
      run.identification ? identificationJson(*run.identification) : nlohmann::json();
  if (!run.identification_error.empty()) out["identification_error"] = run.identification_error;
  out["lto"] = run.replanned ? ltoSummaryJson(*run.replanned) : nlohmann::json();
  return out;
}

}  // namespace

int runSimCommand(const std::vector<std::string>& args) {
  const CommandLine cl(args, {"track",       "raceline",      "vehicle",
                              "plant",       "plant-vehicle", "reference",
                              "horizon",     "laps",          "out",
                              "start",       "max-time",      "track-margin",
                              "delay-steps", "grip-scale",    "qp-cap",
                              "qp-kernel",   "seed",          "steering-weight-scale",
                              "actuator",    "model",         "braking-speed-factor"},
                       {"no-terminal", "no-wheel-inertia", "no-steering-lag", "quiet", "adapt",
                        "grip-observer", "no-grip-observer"});
  if (!cl.positional().empty())
    throw UsageError("unexpected argument '" + cl.positional()[0] + "'");
  const std::string reference_kind = cl.option("reference").value_or("raceline");
  if (reference_kind != "raceline" && reference_kind != "centerline") {
    throw UsageError("--reference must be raceline or centerline");
  }
  const bool adapt = cl.flag("adapt");
  // The identification lap of --adapt starts from rest, as a trackdrive's first lap does: from a
  // flying start a car that differs from its file meets the first corner at the nominal line's
  // speed before anything has been learnt (docs/identify.md).
  const std::string start = cl.option("start").value_or(adapt ? "rest" : "flying");
  if (start != "flying" && start != "rest") throw UsageError("--start must be flying or rest");
  if (adapt && start == "flying") {
    std::cerr << "pitwall: warning: --adapt with --start flying: lap 1 meets the first corner at "
                 "the nominal line's speed, which a car that differs from its file may not hold "
                 "(the identification lap starts from rest by default)\n";
  }
  MpcOptions mpc_options;
  // Without --model the controller predicts with the race line's model (its `# model:` line, read
  // below), as a sim job does; kDefaultModel for a line that does not say.
  const std::optional<std::string> model_flag = cl.option("model");
  const auto model = parseModelKind(model_flag.value_or(toString(kDefaultModel)));
  if (!model) throw UsageError("--model must be car or paper");
  mpc_options.model = *model;
  if (auto h = cl.integer("horizon")) {
    if (*h < 2 || *h > 400) throw UsageError("--horizon must be between 2 and 400 steps");
    mpc_options.horizon = *h;
  }
  mpc_options.terminal_speed_constraint = !cl.flag("no-terminal");
  const auto plant = parsePlantKind(cl.option("plant").value_or("full"));
  if (!plant) throw UsageError("--plant must be full or model");
  if (*plant == PlantKind::Full) mpc_options = withCarSettings(mpc_options);
  if (cl.flag("no-wheel-inertia")) mpc_options.model_wheel_inertia = false;
  if (cl.flag("no-steering-lag")) mpc_options.model_steering_lag = false;
  if (auto w = cl.number("steering-weight-scale")) {
    if (!(*w > 0.0) || *w > 1e6) throw UsageError("--steering-weight-scale must be in (0, 1e6]");
    mpc_options.steering_rate_weight_scale = *w;
  }
  if (auto d = cl.integer("delay-steps")) {
    if (*d < 0 || *d > InputsInFlight::kMaxSteps)
      throw UsageError("--delay-steps must be in [0, 16]");
    mpc_options.delay_steps = *d;
  }
  // Resolved here, PITWALL_QP_KERNEL too, so a bad value is a usage error and not a failed run,
  // and the summary names the kernel the controller is given.
  try {
    mpc_options.qp_kernel = resolveQpKernel(parseQpKernel(cl.option("qp-kernel").value_or("auto")));
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--qp-kernel: ") + e.what());
  }
  if (auto cap = cl.integer("qp-cap")) {
    if (*cap < 0 || *cap > 100000) throw UsageError("--qp-cap must be in [0, 100000] (0 = none)");
    mpc_options.qp_iterations_per_step = *cap;
  }
  if (auto g = cl.number("grip-scale")) {
    if (!(*g > 0.0) || *g > 1.5) throw UsageError("--grip-scale must be in (0, 1.5]");
    mpc_options.grip_scale = *g;
  }
  if (cl.flag("grip-observer") && cl.flag("no-grip-observer")) {
    throw UsageError("--grip-observer and --no-grip-observer exclude each other");
  }
  if (cl.flag("grip-observer")) mpc_options.grip_observer = true;
  if (cl.flag("no-grip-observer")) mpc_options.grip_observer = false;
  if (auto m = cl.number("track-margin")) {
    if (*m < 0.0 || *m > 2.0) throw UsageError("--track-margin must be in [0, 2] m");
    mpc_options.track_margin_m = *m;
  }
  if (auto f = cl.number("braking-speed-factor")) {
    if (*f < 0.0 || *f > 1.5)
      throw UsageError("--braking-speed-factor must be in [0, 1.5] (0 = off)");
    mpc_options.braking_speed_factor = *f;
  }
  const auto actuator = parseActuatorInput(cl.option("actuator").value_or("rates"));
  if (!actuator) throw UsageError("--actuator must be targets or rates");
  mpc_options.actuator = *actuator;
  SimOptions sim_options;
  sim_options.plant = *plant;
  sim_options.actuator = *actuator;
  if (auto laps = cl.integer("laps")) {
    if (*laps < 1 || *laps > 100) throw UsageError("--laps must be between 1 and 100");
    sim_options.laps = *laps;
  }
  if (auto t = cl.number("max-time")) {
    if (*t <= 0.0) throw UsageError("--max-time must be positive (s)");
    sim_options.max_time_s = *t;
  }
  // Another draw of the estimation noise: a lap that completes with one seed only is a lucky lap.
  if (auto seed = cl.integer("seed")) {
    if (*seed < 0) throw UsageError("--seed must be a non-negative integer");
    sim_options.seed = static_cast<std::uint32_t>(*seed);
  }
  if (adapt && !cl.option("laps")) sim_options.laps = 3;
  if (adapt && sim_options.laps < 2) {
    throw UsageError(
        "--adapt needs --laps 2 or more: lap 1 identifies the car, the next drive its line");
  }
  if (adapt && reference_kind == "centerline") {
    throw UsageError(
        "--adapt re-plans the race line: it follows the race line, not the centre line");
  }
  const std::string track_path = cl.required("track");
  const std::string raceline_path = cl.required("raceline");

  return withInputErrors([&] {
    const VehicleParams vehicle =
        cl.option("vehicle") ? loadVehicleFile(*cl.option("vehicle")) : defaultVehicle();
    const Track track = Track::fromSource(loadTrackFile(track_path));
    RaceLine line;
    try {
      line = loadRaceLineFile(raceline_path);
    } catch (const RaceLineError& e) {
      std::cerr << "pitwall: " << e.what() << "\n";
      std::cout << nlohmann::json{{"status", "bad_input"},
                                  {"input", "raceline"},
                                  {"error", e.what()}}
                       .dump()
                << std::endl;
      return static_cast<int>(kExitBadInput);
    }
    if (!model_flag && line.model) mpc_options.model = *line.model;
    const double track_margin = mpc_options.track_margin_m.value_or(vehicle.edge_margin);
    Corridor corridor = corridorOf(vehicle);
    corridor.edge_margin_m = track_margin;
    const std::optional<std::string> corridor_warning = corridorMismatch(line.corridor, corridor);
    if (corridor_warning) std::cerr << "pitwall: warning: " << *corridor_warning << "\n";
    const std::optional<std::string> model_warning = modelMismatch(line.model, mpc_options.model);
    if (model_warning) std::cerr << "pitwall: warning: " << *model_warning << "\n";
    ClosedLoopOptions closed_loop;
    closed_loop.centerline_reference = reference_kind == "centerline";
    closed_loop.flying_start = start == "flying";
    closed_loop.mpc = mpc_options;
    closed_loop.sim = sim_options;
    if (auto plant_vehicle = cl.option("plant-vehicle")) {
      closed_loop.plant_vehicle = loadVehicleFile(*plant_vehicle);
    }
    // Progress on stderr: every completed lap, and where the car is every 5 simulated seconds.
    SimProgressCallback progress;
    if (!cl.flag("quiet")) {
      progress = [&, shown_laps = 0, shown_time = 0.0](const SimProgress& p) mutable {
        if (p.laps_completed == shown_laps && p.sim_time_s < shown_time + 5.0) return true;
        shown_laps = p.laps_completed;
        shown_time = p.sim_time_s;
        const nlohmann::json data = {
            {"sim_time_s", p.sim_time_s}, {"laps_completed", p.laps_completed},
            {"laps", sim_options.laps},   {"s_m", p.s},
            {"last_lap_s", p.last_lap_s}, {"lto_lap_time_s", line.lap_time_s}};
        std::cerr << "pitwall: " << simProgressText(data) << "\n";
        return true;
      };
    }
    std::optional<AdaptiveRun> adaptive;
    if (adapt) {
      adaptive = runAdaptiveClosedLoop(track, vehicle, line, closed_loop, LtoOptions{}, progress);
    }
    const SimResult result =
        adaptive ? adaptive->combined : runClosedLoop(track, vehicle, line, closed_loop, progress);
    nlohmann::json summary = simSummaryJson(result, sim_options.control_period_s);
    if (adaptive) summary["adapt"] = adaptSummaryJson(*adaptive);
    summary["track"] = track_path;
    summary["raceline"] = raceline_path;
    summary["reference"] = reference_kind;
    summary["horizon"] = mpc_options.horizon;
    summary["terminal_constraint"] = mpc_options.terminal_speed_constraint;
    summary["delay_steps"] = mpc_options.delay_steps;
    summary["grip_scale"] = mpc_options.grip_scale;
    summary["grip_observer"] = gripObserverOf(mpc_options);
    summary["qp_iterations_per_step"] = mpc_options.qp_iterations_per_step;
    summary["qp_kernel"] = qpKernelName(mpc_options.qp_kernel);
    summary["track_margin_m"] = track_margin;
    summary["actuator"] = toString(*actuator);
    summary["corridor_warning"] =
        corridor_warning ? nlohmann::json(*corridor_warning) : nlohmann::json();
    summary["model"] = toString(mpc_options.model);
    summary["raceline_model"] =
        line.model ? nlohmann::json(toString(*line.model)) : nlohmann::json();
    summary["model_wheel_inertia"] = mpc_options.model_wheel_inertia;
    summary["model_steering_lag"] = mpc_options.model_steering_lag;
    summary["braking_speed_factor"] = brakingSpeedFactor(mpc_options);
    summary["steering_rate_weight_scale"] = mpc_options.steering_rate_weight_scale;
    summary["lto_lap_time_s"] = line.lap_time_s;
    summary["seed"] = sim_options.seed;
    summary["plant_vehicle"] =
        closed_loop.plant_vehicle ? nlohmann::json(*cl.option("plant-vehicle")) : nlohmann::json();
    if (auto out_path = cl.option("out")) {
      std::ofstream out(*out_path, std::ios::trunc);
      if (out) writeSimLogCsv(out, result);
      if (!out) {
        std::cerr << "pitwall: cannot write " << *out_path << "\n";
        summary["log_error"] = "cannot write " + *out_path;
      }
    }
    std::cerr << "pitwall: " << simResultLine(summary) << "\n";
    std::cout << summary.dump() << std::endl;
    return summary.value("status", "") == "completed" ? static_cast<int>(kExitOk)
                                                      : static_cast<int>(kExitNotSolved);
  });
}

}  // namespace pitwall::cli
