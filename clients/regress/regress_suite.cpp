#include "clients/regress/regress_suite.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace pitwall::regress {

namespace {

namespace fs = std::filesystem;

nlohmann::json readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
}

template <typename T>
nlohmann::json orNull(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

template <typename T>
std::optional<T> optional(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_null()) return std::nullopt;
  return j.at(key).get<T>();
}

Tolerances readTolerances(const nlohmann::json& j, Tolerances base, const std::string& where) {
  if (!j.is_object()) throw std::runtime_error(where + ": must be an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (!it->is_number() || it->get<double>() < 0) {
      throw std::runtime_error(where + "." + k + ": must be a non-negative number");
    }
    const double v = it->get<double>();
    if (k == "lap_time_rel")
      base.lap_time_rel = v;
    else if (k == "lap_time_abs_s")
      base.lap_time_abs_s = v;
    else if (k == "solve_time_factor")
      base.solve_time_factor = v;
    else if (k == "solve_time_abs_s")
      base.solve_time_abs_s = v;
    else if (k == "path_accel_excess_abs")
      base.path_accel_excess_abs = v;
    else if (k == "path_accel_excess_max")
      base.path_accel_excess_max = v;
    else
      throw std::runtime_error(where + "." + k +
                               ": unknown tolerance (lap_time_rel, lap_time_abs_s, "
                               "solve_time_factor, solve_time_abs_s, path_accel_excess_abs, "
                               "path_accel_excess_max)");
  }
  return base;
}

}  // namespace

Suite loadSuite(const std::string& path, const std::optional<std::string>& data_dir_override) {
  const nlohmann::json doc = readJsonFile(path);
  if (!doc.is_object()) throw std::runtime_error(path + ": must be a JSON object");
  Suite suite;
  suite.path = path;
  suite.name = doc.value("name", "");
  if (suite.name.empty()) throw std::runtime_error(path + ": \"name\" is required");
  const fs::path dir = fs::path(path).parent_path();
  const fs::path data_dir =
      data_dir_override ? fs::path(*data_dir_override) : dir / doc.value("data_dir", ".");
  const Tolerances defaults =
      readTolerances(doc.value("tolerances", nlohmann::json::object()), Tolerances{}, "tolerances");
  std::map<std::string, std::optional<std::string>> vehicles = {{"default", std::nullopt}};
  if (doc.contains("vehicles")) {
    for (auto it = doc.at("vehicles").begin(); it != doc.at("vehicles").end(); ++it) {
      if (it->is_null()) {  // the default car, under a name of the suite's choosing
        vehicles[it.key()] = std::nullopt;
        continue;
      }
      if (!it->is_string()) {
        throw std::runtime_error(path + ": vehicles." + it.key() +
                                 ": must be a vehicle file path (relative to the suite) or null");
      }
      vehicles[it.key()] = (dir / it->get<std::string>()).string();
    }
  }
  if (!doc.contains("cases") || !doc.at("cases").is_array() || doc.at("cases").empty()) {
    throw std::runtime_error(path + ": \"cases\" must be a non-empty array");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < doc.at("cases").size(); ++i) {
    const nlohmann::json& c = doc.at("cases")[i];
    const std::string where = path + ": cases[" + std::to_string(i) + "]";
    if (!c.is_object() || !c.contains("track") || !c.at("track").is_string()) {
      throw std::runtime_error(where + ": needs \"track\" (a path under data_dir)");
    }
    RegressCase rc;
    rc.track_path = (data_dir / c.at("track").get<std::string>()).string();
    if (!fs::exists(rc.track_path)) throw std::runtime_error(where + ": no file " + rc.track_path);
    const std::string vehicle = c.value("vehicle", "default");
    const auto v = vehicles.find(vehicle);
    if (v == vehicles.end())
      throw std::runtime_error(where + ": unknown vehicle '" + vehicle + "'");
    rc.vehicle_path = v->second;
    rc.name = c.value("name", fs::path(rc.track_path).stem().string()) + "/" + vehicle;
    if (!names.insert(rc.name).second)
      throw std::runtime_error(where + ": duplicate case " + rc.name);
    if (c.contains("options")) rc.lto_options = c.at("options");
    if (c.contains("sim")) rc.sim_options = c.at("sim");
    rc.tolerances = c.contains("tolerances")
                        ? readTolerances(c.at("tolerances"), defaults, where + ".tolerances")
                        : defaults;
    suite.cases.push_back(std::move(rc));
  }
  return suite;
}

nlohmann::json toJson(const CaseResult& r) {
  return {{"case", r.name},
          {"status", r.status},
          {"model", r.model.empty() ? nlohmann::json() : nlohmann::json(r.model)},
          {"lap_time_s", orNull(r.lap_time_s)},
          {"solve_time_s", orNull(r.solve_time_s)},
          {"iterations", orNull(r.iterations)},
          {"max_path_accel_excess", orNull(r.max_path_accel_excess)},
          {"sim_lap_time_s", orNull(r.sim_lap_time_s)},
          {"job_id", orNull(r.job_id)},
          {"error", r.error}};
}

CaseResult caseResultFromJson(const nlohmann::json& j) {
  CaseResult r;
  r.name = j.at("case").get<std::string>();
  r.status = j.value("status", "");
  if (const auto m = j.find("model"); m != j.end() && m->is_string())
    r.model = m->get<std::string>();
  r.lap_time_s = optional<double>(j, "lap_time_s");
  r.solve_time_s = optional<double>(j, "solve_time_s");
  r.iterations = optional<int>(j, "iterations");
  r.max_path_accel_excess = optional<double>(j, "max_path_accel_excess");
  r.sim_lap_time_s = optional<double>(j, "sim_lap_time_s");
  r.job_id = optional<std::int64_t>(j, "job_id");
  r.error = j.value("error", "");
  return r;
}

RunRecord loadBaseline(const std::string& path) {
  const nlohmann::json doc = readJsonFile(path);
  RunRecord run;
  run.label = "baseline " + path;
  run.created_at = doc.value("created_at", "");
  run.solver_version = doc.value("solver_version", "");
  if (!doc.contains("cases") || !doc.at("cases").is_array()) {
    throw std::runtime_error(path + ": a baseline needs a \"cases\" array");
  }
  for (const nlohmann::json& c : doc.at("cases")) {
    try {
      CaseResult r = caseResultFromJson(c);
      run.results[r.name] = r;
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(path + ": bad case entry: " + e.what());
    }
  }
  return run;
}

void writeBaseline(const std::string& path, const Suite& suite, const RunRecord& run) {
  nlohmann::json cases = nlohmann::json::array();
  for (const RegressCase& c : suite.cases) {
    const auto it = run.results.find(c.name);
    if (it != run.results.end()) cases.push_back(toJson(it->second));
  }
  const nlohmann::json doc = {{"suite", suite.name},
                              {"created_at", run.created_at},
                              {"solver_version", run.solver_version},
                              {"cases", cases}};
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << doc.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + path);
  }
  fs::rename(tmp, path);
}

}  // namespace pitwall::regress
