#include "api/job_options.hpp"

#include <cstdint>
#include <optional>

#include "solver/mpc/inputs_in_flight.hpp"
#include "solver/mpc/mpc_options.hpp"
#include "solver/sim/actuator_input.hpp"

#include "api/json_body.hpp"
#include "solver/lto/lto_grid.hpp"

namespace pitwall::api {

nlohmann::json normalizeLtoOptions(const nlohmann::json& options) {
  FieldReader in(options, "options");
  nlohmann::json out;
  out["scheme"] = in.oneOf("scheme", {"hermite-simpson", "euler"}).value_or("hermite-simpson");
  out["model"] = in.oneOf("model", {"paper", "car"}).value_or("paper");
  out["refine"] = in.boolean("refine").value_or(true);
  out["nodes"] = in.integer("nodes", 0, 20000).value_or(0);
  const std::optional<double> vmax = in.number("vx_max_mps", 1.0, 100.0);
  out["vx_max_mps"] = vmax ? nlohmann::json(*vmax) : nlohmann::json(nullptr);
  out["max_iterations"] = in.integer("max_iterations", 1, 5000).value_or(1000);
  out["tolerance"] = in.number("tolerance", 1e-10, 1e-2).value_or(1e-6);
  out["max_cpu_time_s"] = in.number("max_cpu_time_s", 1.0, 3600.0).value_or(600.0);
  in.rejectUnknown();
  return out;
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

LtoOptions ltoOptionsFromJson(const nlohmann::json& normalized, const Track& track) {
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
