#include "api/job_options.hpp"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <sstream>

#include "solver/mpc/inputs_in_flight.hpp"
#include "solver/mpc/mpc_options.hpp"
#include "solver/sim/actuator_input.hpp"

#include "api/json_body.hpp"
#include "api/problem.hpp"
#include "solver/lto/lto_grid.hpp"
#include "solver/lto/lto_memory.hpp"

namespace pitwall::api {

namespace {

std::string seconds(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

// A grid of `intervals` does not fit the worker: what it needs, what the worker has, and the
// largest grid that fits.
std::string gridTooLarge(int intervals, LtoScheme scheme, const WorkerBounds& bounds) {
  return "a grid of " + std::to_string(intervals) + " intervals needs about " +
         std::to_string((ltoMemoryBytes(intervals, scheme) >> 20) + kWorkerBaseMib) +
         " MiB, more than a worker's " + std::to_string(bounds.memory_mib) +
         " MiB (the server's --worker-memory-mb); at most " +
         std::to_string(maxLtoIntervals(bounds, scheme) - 1) + " nodes with this scheme";
}

}  // namespace

int maxLtoIntervals(const WorkerBounds& bounds, LtoScheme scheme) {
  const std::size_t lto_mib =
      bounds.memory_mib > kWorkerBaseMib ? bounds.memory_mib - kWorkerBaseMib : 0;
  return std::min(LtoOptions{}.max_intervals, ltoIntervalsWithin(lto_mib << 20, scheme));
}

nlohmann::json normalizeLtoOptions(const nlohmann::json& options, const WorkerBounds& bounds) {
  FieldReader in(options, "options");
  nlohmann::json out;
  out["scheme"] = in.oneOf("scheme", {"hermite-simpson", "euler"}).value_or("hermite-simpson");
  out["model"] = in.oneOf("model", {"paper", "car"}).value_or("paper");
  out["refine"] = in.boolean("refine").value_or(true);
  const std::int64_t nodes = in.integer("nodes", 0, 20000).value_or(0);
  const LtoScheme scheme = parseLtoScheme(out["scheme"].get<std::string>());
  if (nodes + 1 > maxLtoIntervals(bounds, scheme)) {
    throw invalidField("options.nodes", gridTooLarge(static_cast<int>(nodes) + 1, scheme, bounds));
  }
  out["nodes"] = nodes;
  const std::optional<double> vmax = in.number("vx_max_mps", 1.0, 100.0);
  out["vx_max_mps"] = vmax ? nlohmann::json(*vmax) : nlohmann::json(nullptr);
  out["max_iterations"] = in.integer("max_iterations", 1, 5000).value_or(1000);
  out["tolerance"] = in.number("tolerance", 1e-10, 1e-2).value_or(1e-6);
  // Ipopt's CPU limit cannot outlast the worker, which is killed at the job time limit.
  const double cpu_limit = std::min(3600.0, bounds.job_time_limit_s);
  const std::optional<double> cpu = in.number("max_cpu_time_s", 1.0, 3600.0);
  if (cpu && *cpu > cpu_limit) {
    throw invalidField("options.max_cpu_time_s",
                       "must be at most " + seconds(cpu_limit) +
                           " s, the server's --job-time-limit, after which the worker is stopped");
  }
  out["max_cpu_time_s"] = cpu.value_or(std::min(600.0, cpu_limit));
  in.rejectUnknown();
  return out;
}

void checkLtoGridFits(const nlohmann::json& normalized, double track_length_m,
                      double max_abs_curvature_per_m, const WorkerBounds& bounds) {
  if (normalized.at("nodes").get<int>() > 0) return;  // checked by normalizeLtoOptions
  const LtoScheme scheme = parseLtoScheme(normalized.at("scheme").get<std::string>());
  const int intervals = defaultLtoNodes(track_length_m, max_abs_curvature_per_m, scheme) + 1;
  if (intervals <= maxLtoIntervals(bounds, scheme)) return;
  throw ApiError(422, "exceeds_worker_limits", "Job too large for a worker",
                 "options.nodes: this track's default grid has " + std::to_string(intervals - 1) +
                     " nodes; " + gridTooLarge(intervals, scheme, bounds),
                 nlohmann::json{{"field", "options.nodes"},
                                {"limit_mib", bounds.memory_mib},
                                {"max_nodes", maxLtoIntervals(bounds, scheme) - 1}});
}

nlohmann::json normalizeSimOptions(const nlohmann::json& options) {
  FieldReader in(options, "options");
  nlohmann::json out;
  out["reference"] = in.oneOf("reference", {"raceline", "centerline"}).value_or("raceline");
  out["horizon"] = in.integer("horizon", 2, 400).value_or(40);
  out["terminal_constraint"] = in.boolean("terminal_constraint").value_or(true);
  out["laps"] = in.integer("laps", 1, 20).value_or(1);
  out["start"] = in.oneOf("start", {"flying", "rest"}).value_or("flying");
  out["max_time_s"] = in.number("max_time_s", 1.0, 3600.0).value_or(300.0);
  out["plant"] = in.oneOf("plant", {"full", "model"}).value_or("full");
  out["grip_scale"] = in.number("grip_scale", 0.05, 1.5).value_or(1.0);
  // The full plant's dead time and latency want the controller's delay compensation (docs/mpc.md).
  out["delay_steps"] = in.integer("delay_steps", 0, InputsInFlight::kMaxSteps)
                           .value_or(out["plant"] == "full" ? kFullPlantDelaySteps : 0);
  // null: the vehicle's edge_margin_m, the corridor its race line was planned in.
  const std::optional<double> margin = in.number("track_margin_m", 0.0, 2.0);
  out["track_margin_m"] = margin ? nlohmann::json(*margin) : nlohmann::json();
  out["actuator"] = in.oneOf("actuator", {"rates", "targets"}).value_or("rates");
  out["model"] = in.oneOf("model", {"paper", "car"}).value_or("paper");
  const auto plant_vehicle = in.integer("plant_vehicle_id", 1, INT64_MAX);
  out["plant_vehicle_id"] = plant_vehicle ? nlohmann::json(*plant_vehicle) : nlohmann::json();
  in.rejectUnknown();
  return out;
}

LtoOptions ltoOptionsFromJson(const nlohmann::json& normalized, const Track& track,
                              const WorkerBounds& bounds) {
  LtoOptions o;
  // Jobs stored before the option existed were solved with the paper's Euler.
  o.scheme = parseLtoScheme(normalized.value("scheme", std::string("euler")));
  // Jobs stored before the option existed were solved with the paper's model.
  o.model = *parseModelKind(normalized.value("model", std::string("paper")));
  o.refine = normalized.value("refine", true);
  const int nodes = normalized.at("nodes").get<int>();
  o.nodes = nodes > 0 ? nodes : defaultLtoNodes(track, o.scheme);
  if (!normalized.at("vx_max_mps").is_null()) o.vx_max = normalized.at("vx_max_mps").get<double>();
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
  // The controller's model, and with it the `model` plant's (runClosedLoop); jobs stored before
  // the option existed predicted with the paper's.
  o.mpc.model = *parseModelKind(normalized.value("model", std::string("paper")));
  o.sim.model = o.mpc.model;
  return o;
}

}  // namespace pitwall::api
