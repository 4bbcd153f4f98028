#include "api/sweep_options.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "api/job_option_table.hpp"
#include "api/json_body.hpp"
#include "api/problem.hpp"
#include "solver/vehicle/nearest_key.hpp"
#include "solver/vehicle/vehicle_error.hpp"
#include "solver/vehicle/vehicle_schema.hpp"
#include "solver/vehicle/vehicle_validation.hpp"

namespace pitwall::api {

namespace {

using nlohmann::json;

// A numeric option of the problem. Not `nodes`: it is the grid, which each point takes from its
// neighbour (a convergence study is tests/bench/lto_convergence.sh).
bool sweepableOption(const JobOption& option) {
  return (option.kind == OptionKind::Number || option.kind == OptionKind::Integer) &&
         option.name != "nodes";
}

// "options.vx_max_mps" names the LTO option where a vehicle field has the same name.
constexpr const char* kOptionPrefix = "options.";

std::string optionName(const std::string& key) {
  const std::string prefix = kOptionPrefix;
  return key.rfind(prefix, 0) == 0 ? key.substr(prefix.size()) : key;
}

std::vector<KnownKey> sweepableKeys() {
  std::vector<KnownKey> keys;
  for (const VehicleField& field : vehicleFields()) keys.push_back({field.path, field.aliases});
  for (const JobOption* option : jobOptionsOf("lto")) {
    if (sweepableOption(*option)) keys.push_back({option->name, {}});
  }
  return keys;
}

std::string text(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

ApiError unknownParameter(const std::string& field, const std::string& name) {
  std::string detail = "'" + name +
                       "' is neither a vehicle field (docs/vehicle.md) nor a numeric LTO option "
                       "(GET /v1/job-options)";
  json extra = {{"field", field}};
  if (const auto hint = nearestKey(name, sweepableKeys())) {
    detail += "; did you mean '" + *hint + "'?";
    extra["nearest_key"] = *hint;
  }
  return ApiError(400, "unknown_parameter", "Unknown sweep parameter", field + ": " + detail,
                  extra);
}

// Every corner of the sweep's box through the vehicle's own validation: a parameter's range and
// the checks between parameters (vx_min < vx_max) hold inside the box when they hold at its
// corners, since each point moves one or two parameters linearly.
void checkVehicleCorners(const std::vector<SweepParameter>& parameters,
                         const VehicleParams& vehicle) {
  const int corners = 1 << parameters.size();
  for (int c = 0; c < corners; ++c) {
    VehicleParams car = vehicle;
    for (std::size_t i = 0; i < parameters.size(); ++i) {
      if (!parameters[i].vehicle_field) continue;
      const auto& values = parameters[i].axis.values;
      findVehicleField(parameters[i].axis.key)->member(car) =
          (c >> i) & 1 ? values.back() : values.front();
    }
    try {
      validate(car);
    } catch (const VehicleError& e) {
      std::size_t index = 0;
      while (index < parameters.size() && parameters[index].axis.key != e.key()) ++index;
      const std::string field =
          "options.params[" + std::to_string(index < parameters.size() ? index : 0) + "]";
      throw ApiError(400, "out_of_range", "Sweep value out of range",
                     field + ": the sweep reaches a car the vehicle schema refuses: " + e.what(),
                     json{{"field", field}, {"key", e.key()}});
    }
  }
}

void checkOptionRange(const JobOption& option, const SweepAxis& axis, const std::string& field) {
  for (const double v : axis.values) {
    const bool whole = option.kind != OptionKind::Integer || v == std::floor(v);
    if (v >= option.min && v <= option.max && whole) continue;
    const std::string unit = option.unit.empty() ? "" : " " + option.unit;
    const std::string range = "[" + text(option.min) + ", " + text(option.max) + "]" + unit;
    throw ApiError(
        400, "out_of_range", "Sweep value out of range",
        field + ": " + option.name + " = " + text(v) +
            (whole ? " is out of range: must be in " + range
                   : " is not a whole number (the option is an integer in " + range + ")"),
        json{{"field", field}, {"key", option.name}, {"min", option.min}, {"max", option.max}});
  }
}

SweepParameter parameterFrom(const json& item, const std::string& field) {
  if (!item.is_object()) throw invalidField(field, "must be an object {name, from, to, points}");
  FieldReader in(item, field);
  const auto name = in.string("name", 200);
  if (!name || name->empty()) throw invalidField(field + ".name", "required");
  const auto from = in.number("from", -1e12, 1e12);
  if (!from) throw invalidField(field + ".from", "required");
  const double to = in.number("to", -1e12, 1e12).value_or(*from);
  const int points = static_cast<int>(in.integer("points", 1, kMaxSweepPoints).value_or(1));
  in.rejectUnknown();
  if (points == 1 && to != *from) {
    throw invalidField(field + ".points", "one point cannot span from " + text(*from) + " to " +
                                              text(to) + "; give points >= 2");
  }
  SweepParameter p;
  p.axis = {*name, linspace(*from, to, points)};
  const bool explicit_option = optionName(*name) != *name;
  if (const VehicleField* vehicle_field = explicit_option ? nullptr : findVehicleField(*name)) {
    p.unit = vehicle_field->unit == "-" ? "" : vehicle_field->unit;
    return p;
  }
  const JobOption* option = findJobOption("lto", optionName(*name));
  if (!option) throw unknownParameter(field + ".name", *name);
  if (!sweepableOption(*option)) {
    throw invalidField(field + ".name", "the LTO option '" + *name +
                                            "' cannot be swept: only numeric options of the "
                                            "problem (not a choice, a switch or the grid's nodes)");
  }
  checkOptionRange(*option, p.axis, field);
  p.vehicle_field = false;
  p.unit = option->unit;
  return p;
}

}  // namespace

std::vector<int> SweepSpec::sizes() const {
  std::vector<int> out;
  for (const SweepParameter& p : parameters) out.push_back(static_cast<int>(p.axis.values.size()));
  return out;
}

int SweepSpec::points() const {
  int n = 1;
  for (const int s : sizes()) n *= s;
  return n;
}

json normalizeSweepOptions(const json& options, const VehicleParams& vehicle,
                           const WorkerBounds& bounds) {
  if (!options.is_object()) throw invalidField("options", "must be an object");
  FieldReader in(options, "options");
  const auto params = in.array("params");
  json lto = options;
  lto.erase("params");
  if (!params || params->empty() || params->size() > 2) {
    throw invalidField("options.params",
                       "required: one or two parameters [{\"name\": \"mass_kg\", \"from\": 150, "
                       "\"to\": 250, \"points\": 11}]");
  }
  std::vector<SweepParameter> parameters;
  std::set<std::string> names;
  for (std::size_t i = 0; i < params->size(); ++i) {
    const std::string field = "options.params[" + std::to_string(i) + "]";
    parameters.push_back(parameterFrom((*params)[i], field));
    if (!names.insert(parameters.back().axis.key).second) {
      throw invalidField(field + ".name", "'" + parameters.back().axis.key + "' is swept twice");
    }
  }
  long long total = 1;
  for (const SweepParameter& p : parameters) total *= static_cast<long long>(p.axis.values.size());
  if (total > kMaxSweepPoints) {
    throw ApiError(
        400, "too_many_points", "Sweep too large",
        "options.params: " + std::to_string(total) + " points; a sweep has at most " +
            std::to_string(kMaxSweepPoints) + " (20 x 20)",
        json{{"field", "options.params"}, {"points", total}, {"max_points", kMaxSweepPoints}});
  }
  checkVehicleCorners(parameters, vehicle);
  json stored_params = json::array();
  for (const SweepParameter& p : parameters) {
    stored_params.push_back({{"name", p.axis.key},
                             {"from", p.axis.values.front()},
                             {"to", p.axis.values.back()},
                             {"points", p.axis.values.size()},
                             {"kind", p.vehicle_field ? "vehicle" : "lto_option"},
                             {"unit", p.unit}});
  }
  json stored = normalizeJobOptions("lto", lto, bounds);
  stored["params"] = stored_params;
  return stored;
}

SweepSpec sweepSpecFromJson(const json& normalized) {
  SweepSpec spec;
  for (const json& p : normalized.at("params")) {
    SweepParameter parameter;
    parameter.axis = {
        p.at("name").get<std::string>(),
        linspace(p.at("from").get<double>(), p.at("to").get<double>(), p.at("points").get<int>())};
    parameter.vehicle_field = p.at("kind").get<std::string>() == "vehicle";
    parameter.unit = p.value("unit", "");
    spec.parameters.push_back(std::move(parameter));
  }
  spec.lto_options = normalized;
  spec.lto_options.erase("params");
  return spec;
}

void applySweepPoint(const SweepSpec& spec, int point, VehicleParams& vehicle, json& lto_options) {
  std::vector<SweepAxis> axes;
  for (const SweepParameter& p : spec.parameters) axes.push_back(p.axis);
  const std::vector<double> values = pointValues(axes, point);
  lto_options = spec.lto_options;
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const SweepParameter& p = spec.parameters[i];
    if (p.vehicle_field) {
      findVehicleField(p.axis.key)->member(vehicle) = values[i];
    } else if (findJobOption("lto", optionName(p.axis.key))->kind == OptionKind::Integer) {
      lto_options[optionName(p.axis.key)] = static_cast<std::int64_t>(std::llround(values[i]));
    } else {
      lto_options[optionName(p.axis.key)] = values[i];
    }
  }
}

json sweepPointValues(const SweepSpec& spec, int point) {
  std::vector<SweepAxis> axes;
  for (const SweepParameter& p : spec.parameters) axes.push_back(p.axis);
  const std::vector<double> values = pointValues(axes, point);
  json out = json::object();
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    out[spec.parameters[i].axis.key] = values[i];
  }
  return out;
}

}  // namespace pitwall::api
