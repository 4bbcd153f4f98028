#include "api/job_options.hpp"

#include <algorithm>

#include "api/job_option_table.hpp"
#include "api/problem.hpp"
#include "solver/lto/lto_grid.hpp"
#include "solver/mpc/mpc_options.hpp"
#include "solver/sim/actuator_input.hpp"
#include "solver/vehicle/model_kind.hpp"

namespace pitwall::api {

namespace {

// The model of a job's stored options; a job stored before `model` existed was solved and driven
// with the paper's.
ModelKind storedModelOf(const nlohmann::json& options) {
  if (!options.is_object()) return ModelKind::Paper;
  return *parseModelKind(options.value("model", std::string("paper")));
}

}  // namespace

nlohmann::json normalizeLtoOptions(const nlohmann::json& options, const WorkerBounds& bounds) {
  return normalizeJobOptions("lto", options, bounds);
}

void checkLtoGridFits(const nlohmann::json& normalized, double track_length_m,
                      double max_abs_curvature_per_m, const WorkerBounds& bounds) {
  if (normalized.at("nodes").get<int>() > 0) return;  // checked by normalizeLtoOptions
  const LtoScheme scheme = parseLtoScheme(normalized.at("scheme").get<std::string>());
  const int intervals = defaultLtoNodes(track_length_m, max_abs_curvature_per_m, scheme) + 1;
  if (intervals <= maxLtoIntervals(bounds, scheme)) return;
  throw ApiError(422, "exceeds_worker_limits", "Job too large for a worker",
                 "options.nodes: this track's default grid has " + std::to_string(intervals - 1) +
                     " nodes; " + gridTooLargeText(intervals, scheme, bounds),
                 nlohmann::json{{"field", "options.nodes"},
                                {"limit_mib", bounds.memory_mib},
                                {"max_nodes", maxLtoIntervals(bounds, scheme) - 1}});
}

nlohmann::json normalizeSimOptions(const nlohmann::json& options) {
  return normalizeJobOptions("sim", options, WorkerBounds{});
}

nlohmann::json simOptionsOnLine(const nlohmann::json& options, const nlohmann::json& lto_options) {
  // A null model is the default spelled out, as for every option.
  if (!options.is_object()) return options;
  const auto given = options.find("model");
  if (given != options.end() && !given->is_null()) return options;
  nlohmann::json with_model = options;
  with_model["model"] = toString(storedModelOf(lto_options));
  return with_model;
}

LtoOptions ltoOptionsFromJson(const nlohmann::json& normalized, const Track& track,
                              const WorkerBounds& bounds) {
  LtoOptions o;
  // Jobs stored before the option existed were solved with the paper's Euler.
  o.scheme = parseLtoScheme(normalized.value("scheme", std::string("euler")));
  o.model = storedModelOf(normalized);
  o.refine = normalized.value("refine", true);
  const int nodes = normalized.at("nodes").get<int>();
  o.nodes = nodes > 0 ? nodes : defaultLtoNodes(track, o.scheme);
  if (!normalized.at("vx_max_mps").is_null()) o.vx_max = normalized.at("vx_max_mps").get<double>();
  // Jobs stored before the option existed had no budget.
  const auto budget = normalized.find("energy_per_lap_kwh");
  if (budget != normalized.end() && budget->is_number()) {
    o.energy_per_lap_kwh = budget->get<double>();
  }
  o.max_iterations = normalized.at("max_iterations").get<int>();
  o.tolerance = normalized.at("tolerance").get<double>();
  o.max_cpu_time_s = normalized.at("max_cpu_time_s").get<double>();
  o.max_intervals = std::max(o.nodes + 1, maxLtoIntervals(bounds, o.scheme));
  return o;
}

SimJobOptions simOptionsFromJson(const nlohmann::json& normalized) {
  SimJobOptions o;
  // Jobs stored before the plant option existed ran on the model.
  o.sim.plant = *parsePlantKind(normalized.value("plant", "model"));
  // What the controller knows of a car with wheels and a steering lag; the delay and the margin
  // are job options and are set from the job below.
  if (o.sim.plant == PlantKind::Full) o.mpc = withCarSettings(o.mpc);
  o.centerline_reference = normalized.at("reference").get<std::string>() == "centerline";
  o.flying_start = normalized.at("start").get<std::string>() == "flying";
  o.mpc.horizon = normalized.at("horizon").get<int>();
  o.mpc.terminal_speed_constraint = normalized.at("terminal_constraint").get<bool>();
  o.sim.laps = normalized.at("laps").get<int>();
  o.sim.max_time_s = normalized.at("max_time_s").get<double>();
  o.mpc.delay_steps = normalized.value("delay_steps", 0);
  o.mpc.grip_scale = normalized.value("grip_scale", 1.0);
  // Missing (jobs stored before the option) or null: the vehicle's edge margin.
  const auto margin = normalized.find("track_margin_m");
  if (margin != normalized.end() && margin->is_number())
    o.mpc.track_margin_m = margin->get<double>();
  // Jobs stored before the option existed drove a rate-integrating ECU.
  const auto actuator = parseActuatorInput(normalized.value("actuator", std::string("rates")));
  o.sim.actuator = actuator ? *actuator : ActuatorInput::Rates;
  o.mpc.actuator = o.sim.actuator;
  // The controller's model, and with it the `model` plant's (runClosedLoop).
  o.mpc.model = storedModelOf(normalized);
  o.sim.model = o.mpc.model;
  // Jobs stored before the option existed drove without it.
  o.mpc.grip_observer = normalized.value("grip_observer", false);
  return o;
}

}  // namespace pitwall::api
