#include "api/job_option_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>

#include "api/json_body.hpp"
#include "api/problem.hpp"
#include "solver/mpc/inputs_in_flight.hpp"
#include "solver/mpc/mpc_options.hpp"
#include "solver/vehicle/model_kind.hpp"

namespace pitwall::api {

namespace {

using nlohmann::json;

std::string shortNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// Ipopt's CPU limit cannot outlast the worker, which is killed at the job time limit.
double cpuLimit(const WorkerBounds& bounds) {
  return std::min(3600.0, bounds.job_time_limit_s);
}

JobOption choice(std::string type, std::string name, std::vector<std::string> choices,
                 std::string label, std::string doc) {
  JobOption o;
  o.job_type = std::move(type);
  o.name = std::move(name);
  o.kind = OptionKind::Choice;
  o.fixed_default = choices.front();
  o.choices = std::move(choices);
  o.label = std::move(label);
  o.doc = std::move(doc);
  return o;
}

// The models of LTO and sim jobs, the levels' default first (choice() defaults to the first).
std::vector<std::string> modelChoices() {
  const ModelKind other = kDefaultModel == ModelKind::Car ? ModelKind::Paper : ModelKind::Car;
  return {toString(kDefaultModel), toString(other)};
}

JobOption boolean(std::string type, std::string name, bool fallback, std::string label,
                  std::string doc) {
  JobOption o;
  o.job_type = std::move(type);
  o.name = std::move(name);
  o.kind = OptionKind::Boolean;
  o.fixed_default = fallback;
  o.label = std::move(label);
  o.doc = std::move(doc);
  return o;
}

JobOption ranged(std::string type, std::string name, OptionKind kind, double min, double max,
                 json fallback, std::string unit, std::string label, std::string doc) {
  JobOption o;
  o.job_type = std::move(type);
  o.name = std::move(name);
  o.kind = kind;
  o.min = min;
  o.max = max;
  o.fixed_default = std::move(fallback);
  o.nullable = o.fixed_default.is_null();
  o.unit = std::move(unit);
  o.label = std::move(label);
  o.doc = std::move(doc);
  return o;
}

std::vector<JobOption> ltoOptions() {
  std::vector<JobOption> t;
  t.push_back(choice("lto", "scheme", {"hermite-simpson", "euler"}, "scheme",
                     "The transcription: Hermite-Simpson collocation, or the paper's forward "
                     "Euler, kept to reproduce the paper (its line turns tighter than the "
                     "model's yaw rate where the curvature ramps; docs/lto.md)."));
  t.push_back(choice("lto", "model", modelChoices(), "model",
                     "The car the LTO plans with: the vehicle file's whole car (downforce, load "
                     "transfer, the Magic Formula with E per wheel, wheel inertia, the steering "
                     "rate), or the paper's bicycle model, kept to reproduce the paper "
                     "(docs/vehicle.md \"Models\")."));
  t.push_back(boolean("lto", "refine", true, "refine the grid",
                      "Halve the intervals where the exported line asks for more grip than the "
                      "model gives and solve again, at most 4 rounds (Hermite-Simpson only)."));
  JobOption nodes = ranged(
      "lto", "nodes", OptionKind::Integer, 0, 20000, 0, "", "nodes N (0 = the scheme's grid)",
      "The paper's N (N + 1 intervals); 0 is the scheme's default grid: Hermite-Simpson "
      "ds = 0.3/max|kappa| within [0.5, 3] m, Euler N = 1000 or ds <= 1 m. At most what fits a "
      "worker's memory (--worker-memory-mb).");
  nodes.check = [](const json& value, const OptionContext& c) {
    const LtoScheme scheme = parseLtoScheme(c.so_far.at("scheme").get<std::string>());
    const std::int64_t n = value.get<std::int64_t>();
    if (n + 1 > maxLtoIntervals(c.bounds, scheme)) {
      throw invalidField("options.nodes",
                         gridTooLargeText(static_cast<int>(n) + 1, scheme, c.bounds));
    }
  };
  t.push_back(nodes);
  JobOption vmax = ranged("lto", "vx_max_mps", OptionKind::Number, 1.0, 100.0, nullptr, "m/s",
                          "vₓ max [m/s] (empty = none)",
                          "Upper bound on v_x, tighter than the vehicle's vx_max_mps (the "
                          "paper used 17 m/s); null: the vehicle's.");
  vmax.cli_aliases = {"vmax"};
  t.push_back(vmax);
  t.push_back(ranged("lto", "energy_per_lap_kwh", OptionKind::Number, 0.001, 100.0, nullptr, "kWh",
                     "energy per lap [kWh] (empty = none)",
                     "The accumulator energy one lap may take: drive power over the drivetrain "
                     "efficiency, less regenerated braking (docs/lto.md \"Power and energy\"); "
                     "the result gives seconds_per_kwh. null: no budget."));
  JobOption iterations =
      ranged("lto", "max_iterations", OptionKind::Integer, 1, 5000, 1000, "", "iteration limit",
             "Ipopt's iteration limit for the solve of one grid.");
  iterations.cli_aliases = {"max-iter"};
  t.push_back(iterations);
  t.push_back(ranged("lto", "tolerance", OptionKind::Number, 1e-10, 1e-2, 1e-6, "", "tolerance",
                     "Ipopt's tol: the scaled NLP error at which a solve stops."));
  JobOption cpu = ranged("lto", "max_cpu_time_s", OptionKind::Number, 1.0, 3600.0, 600.0, "s",
                         "CPU time limit [s]",
                         "Ipopt's CPU-time limit (Ipopt 3.11 has no wall-time limit); at most "
                         "the server's --job-time-limit, after which the worker is stopped.");
  cpu.default_of = [](const OptionContext& c) { return json(std::min(600.0, cpuLimit(c.bounds))); };
  cpu.default_text = "600, or --job-time-limit if smaller";
  cpu.check = [](const json& value, const OptionContext& c) {
    if (value.get<double>() > cpuLimit(c.bounds)) {
      throw invalidField("options.max_cpu_time_s",
                         "must be at most " + shortNumber(cpuLimit(c.bounds)) +
                             " s, the server's --job-time-limit, after which the worker is "
                             "stopped");
    }
  };
  t.push_back(cpu);
  return t;
}

std::vector<JobOption> simOptions() {
  std::vector<JobOption> t;
  t.push_back(choice("sim", "reference", {"raceline", "centerline"}, "reference",
                     "The path MPC-Curv follows: the LTO's race line, or the track's centre line "
                     "with the race line's speeds."));
  t.push_back(ranged("sim", "horizon", OptionKind::Integer, 2, 400, 40, "steps",
                     "horizon [steps of 25 ms]",
                     "MPC-Curv's horizon in control periods of 25 ms (40 = 1 s, the paper's)."));
  JobOption terminal = boolean("sim", "terminal_constraint", true, "terminal speed bound",
                               "Bound the speed at the horizon's end by the LTO's speed profile "
                               "(paper section III-B).");
  terminal.cli_aliases = {"terminal"};
  t.push_back(terminal);
  t.push_back(ranged("sim", "laps", OptionKind::Integer, 1, 20, 1, "", "laps",
                     "Timed laps to drive; the run ends after them."));
  t.push_back(choice("sim", "start", {"flying", "rest"}, "start",
                     "flying: on the race line's first point at its speed; rest: standing at "
                     "s = 0 with v = 0, as on the grid."));
  JobOption time = ranged("sim", "max_time_s", OptionKind::Number, 1.0, 3600.0, 300.0, "s",
                          "simulated time limit [s]",
                          "The run ends (time_limit) after this much simulated time.");
  time.cli_aliases = {"max-time"};
  t.push_back(time);
  t.push_back(choice("sim", "plant", {"full", "model"}, "plant",
                     "The simulated car: full (aero, load transfer, combined slip, actuator lags "
                     "and dead time, wheel inertia, estimation noise and latency) or model (the "
                     "controller's own equations; docs/sim.md)."));
  t.push_back(ranged("sim", "grip_scale", OptionKind::Number, 0.05, 1.5, 1.0, "",
                     "grip the controller assumes",
                     "The share of the vehicle's grip the controller plans with."));
  JobOption delay = ranged("sim", "delay_steps", OptionKind::Integer, 0, InputsInFlight::kMaxSteps,
                           0, "steps", "delay compensation [steps]",
                           "The controller's delay compensation in control periods "
                           "(docs/mpc.md).");
  // The full plant's dead time and latency want the controller's delay compensation.
  delay.default_of = [](const OptionContext& c) {
    return json(c.so_far.at("plant") == "full" ? kFullPlantDelaySteps : 0);
  };
  delay.default_text = std::to_string(kFullPlantDelaySteps) + " on the full plant, 0 on the model";
  t.push_back(delay);
  JobOption margin = ranged("sim", "track_margin_m", OptionKind::Number, 0.0, 2.0, nullptr, "m",
                            "back-off from the edges [m] (empty = the car's)",
                            "How far inside the edges the controller plans the car's outline; "
                            "null: the vehicle's edge_margin_m, the corridor its race line was "
                            "planned in.");
  margin.cli_aliases = {"track-margin"};
  t.push_back(margin);
  t.push_back(choice("sim", "actuator", {"rates", "targets"}, "actuator",
                     "How the simulated car takes the command: rates its ECU integrates, or the "
                     "controller's steering-angle and torque targets (docs/sim.md)."));
  JobOption sim_model =
      choice("sim", "model", modelChoices(), "model",
             "The controller's equations, and the model plant's: the vehicle file's whole car "
             "(with the lags on the full plant), or the paper's bicycle model, kept to "
             "reproduce the paper (docs/vehicle.md \"Models\"). Unset: the race line's, so a line "
             "is driven by its own model's controller.");
  // The request is normalized after simOptionsOnLine has put the LTO job's model in.
  sim_model.default_text = "the LTO job's model";
  t.push_back(sim_model);
  JobOption observer =
      boolean("sim", "grip_observer", false, "learn the grip while driving",
              "Learn the car's grip from its measured lateral and yaw accelerations and plan "
              "with it once it is clearly below grip_scale's (docs/mpc.md \"The grip "
              "observer\"); the result's learnt_grip says what was learnt.");
  // The car model's line spends the margin the paper's leaves: with it the controller learns.
  observer.default_of = [](const OptionContext& c) { return json(c.so_far.at("model") == "car"); };
  observer.default_text = "true with model car, false with paper";
  t.push_back(observer);
  JobOption plant_vehicle =
      ranged("sim", "plant_vehicle_id", OptionKind::Id, 1, 0, nullptr, "", "plant vehicle",
             "A stored vehicle the plant simulates instead of the job's car "
             "(422 if unknown); null: the job's car.");
  t.push_back(plant_vehicle);
  return t;
}

std::vector<JobOption> identifyOptions() {
  std::vector<JobOption> t;
  t.push_back(choice("identify", "model", {"car", "paper"}, "model",
                     "The equations the residuals are taken with, and the LTO of the identified "
                     "car solved with: the vehicle file's whole car (physical values), or the "
                     "paper's bicycle model (effective values; docs/identify.md)."));
  return t;
}

std::vector<JobOption> buildTable() {
  std::vector<JobOption> t = ltoOptions();
  for (JobOption& o : simOptions()) t.push_back(std::move(o));
  for (JobOption& o : identifyOptions()) t.push_back(std::move(o));
  return t;
}

std::optional<json> readOption(FieldReader& in, const JobOption& o) {
  switch (o.kind) {
    case OptionKind::Integer:
      if (auto v = in.integer(o.name, static_cast<std::int64_t>(o.min),
                              static_cast<std::int64_t>(o.max))) {
        return json(*v);
      }
      return std::nullopt;
    case OptionKind::Number:
      if (auto v = in.number(o.name, o.min, o.max)) return json(*v);
      return std::nullopt;
    case OptionKind::Boolean:
      if (auto v = in.boolean(o.name)) return json(*v);
      return std::nullopt;
    case OptionKind::Choice:
      if (auto v = in.oneOf(o.name, o.choices)) return json(*v);
      return std::nullopt;
    case OptionKind::Id:
      if (auto v = in.integer(o.name, 1, INT64_MAX)) return json(*v);
      return std::nullopt;
  }
  return std::nullopt;
}

std::string rangeText(const JobOption& o) {
  std::string text;
  switch (o.kind) {
    case OptionKind::Integer:
    case OptionKind::Number:
      text = shortNumber(o.min) + " to " + shortNumber(o.max);
      break;
    case OptionKind::Boolean:
      text = "true, false";
      break;
    case OptionKind::Choice:
      for (const std::string& c : o.choices) text += (text.empty() ? "`" : ", `") + c + "`";
      break;
    case OptionKind::Id:
      text = "a stored id";
      break;
  }
  return o.nullable ? text + ", or null" : text;
}

// A table cell: a '|' would end it.
std::string cell(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string defaultText(const JobOption& o) {
  if (!o.default_text.empty()) return o.default_text;
  if (o.fixed_default.is_string()) return "`" + o.fixed_default.get<std::string>() + "`";
  return o.fixed_default.dump();
}

}  // namespace

const char* toString(OptionKind kind) {
  switch (kind) {
    case OptionKind::Integer:
      return "integer";
    case OptionKind::Number:
      return "number";
    case OptionKind::Boolean:
      return "boolean";
    case OptionKind::Choice:
      return "choice";
    case OptionKind::Id:
      return "id";
  }
  return "?";
}

const std::vector<JobOption>& jobOptionTable() {
  static const std::vector<JobOption> table = buildTable();
  return table;
}

std::vector<const JobOption*> jobOptionsOf(const std::string& job_type) {
  std::vector<const JobOption*> out;
  for (const JobOption& o : jobOptionTable()) {
    if (o.job_type == job_type) out.push_back(&o);
  }
  return out;
}

const JobOption* findJobOption(const std::string& job_type, const std::string& name) {
  for (const JobOption* o : jobOptionsOf(job_type)) {
    if (o->name == name) return o;
  }
  return nullptr;
}

// `pitwall submit` queues LTO and sim jobs; an identify job is queued with the API.
bool hasCliFlag(const JobOption& option) {
  return option.job_type == "lto" || option.job_type == "sim";
}

std::string cliFlagOf(const JobOption& option) {
  std::string flag = "--" + option.name;
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

json defaultOf(const JobOption& option, const OptionContext& context) {
  return option.default_of ? option.default_of(context) : option.fixed_default;
}

json normalizeJobOptions(const std::string& job_type, const json& options,
                         const WorkerBounds& bounds) {
  FieldReader in(options, "options");
  json out = json::object();
  for (const JobOption* o : jobOptionsOf(job_type)) {
    const OptionContext context{out, bounds};
    std::optional<json> value = readOption(in, *o);
    if (value && o->check) o->check(*value, context);
    out[o->name] = value ? std::move(*value) : defaultOf(*o, context);
  }
  in.rejectUnknown();
  return out;
}

json jobOptionFieldsJson(const std::string& job_type, const WorkerBounds& bounds) {
  json fields = json::array();
  json defaults = json::object();
  for (const JobOption* o : jobOptionsOf(job_type)) {
    const json value = defaultOf(*o, OptionContext{defaults, bounds});
    defaults[o->name] = value;
    json f = {
        {"name", o->name},         {"kind", toString(o->kind)},
        {"nullable", o->nullable}, {"default", value},
        {"unit", o->unit},         {"label", o->label},
        {"doc", o->doc},           {"cli_flag", hasCliFlag(*o) ? json(cliFlagOf(*o)) : json()}};
    if (o->kind == OptionKind::Integer) {
      f["min"] = static_cast<std::int64_t>(o->min);
      f["max"] = static_cast<std::int64_t>(o->max);
    } else if (o->kind == OptionKind::Number) {
      f["min"] = o->min;
      f["max"] = o->max;
    }
    if (o->kind == OptionKind::Choice) f["choices"] = o->choices;
    if (!o->default_text.empty()) f["default_text"] = o->default_text;
    fields.push_back(std::move(f));
  }
  return fields;
}

std::string jobOptionsMarkdown(const WorkerBounds& bounds) {
  (void)bounds;  // the defaults that depend on the server are given in words
  std::ostringstream md;
  for (const char* type : {"lto", "sim", "identify"}) {
    md << "| " << type << " option | values | default | unit | what | `pitwall submit` |\n"
       << "|---|---|---|---|---|---|\n";
    for (const JobOption* o : jobOptionsOf(type)) {
      std::string flag = "-";
      if (hasCliFlag(*o)) {
        flag = cliFlagOf(*o);
        if (o->kind == OptionKind::Boolean) flag += ", --no-" + cliFlagOf(*o).substr(2);
        for (const std::string& alias : o->cli_aliases) {
          flag += std::string(", --") + (o->kind == OptionKind::Boolean ? "no-" : "") + alias;
        }
        flag = "`" + flag + "`";
      }
      md << "| `" << o->name << "` | " << rangeText(*o) << " | " << defaultText(*o) << " | "
         << (o->unit.empty() ? "-" : o->unit) << " | " << cell(o->doc) << " | " << flag << " |\n";
    }
    md << "\n";
  }
  return md.str();
}

}  // namespace pitwall::api
