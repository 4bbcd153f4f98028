#include "api/sweep_table.hpp"

#include <cmath>
#include <map>
#include <sstream>

namespace pitwall::api {

namespace {

using nlohmann::json;

bool isEnergyBudget(const SweepParameter& p) {
  return !p.vehicle_field &&
         (p.axis.key == "energy_per_lap_kwh" || p.axis.key == "options.energy_per_lap_kwh");
}

// Whether the points solve with an energy budget: swept, or the same for every point.
bool hasEnergyBudget(const SweepSpec& spec) {
  for (const SweepParameter& p : spec.parameters) {
    if (isEnergyBudget(p)) return true;
  }
  return spec.lto_options.value("energy_per_lap_kwh", json()).is_number();
}

// The swept parameters' own sensitivities (a vehicle field: its key in the point's
// sensitivities; the energy budget: the point's seconds per kWh; another LTO option has none).
json sweptSensitivities(const SweepSpec& spec, const json& summary) {
  json out = json::object();
  for (const SweepParameter& p : spec.parameters) {
    out[p.axis.key] = isEnergyBudget(p) ? summary.value("seconds_per_kwh", json()) : json();
  }
  const json* list = nullptr;
  if (summary.contains("sensitivities") && summary["sensitivities"].contains("parameters")) {
    list = &summary["sensitivities"]["parameters"];
  }
  if (!list) return out;
  for (const json& s : *list) {
    const std::string key = s.value("key", "");
    if (out.contains(key) && out[key].is_null()) out[key] = s.value("s_per_unit", json());
  }
  return out;
}

std::string csvCell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number()) {
    std::ostringstream out;
    out.precision(10);
    out << v.get<double>();
    return out.str();
  }
  // Text: quoted when it holds a separator or a quote (RFC 4180, quotes doubled), line breaks
  // as spaces.
  std::string text = v.is_string() ? v.get<std::string>() : v.dump();
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string cell = "\"";
  for (const char c : text) {
    if (c == '"')
      cell += "\"\"";
    else if (c == '\n' || c == '\r')
      cell += ' ';
    else
      cell += c;
  }
  return cell + "\"";
}

}  // namespace

json sweepTableJson(const storage::JobRecord& job, const SweepSpec& spec,
                    const std::vector<storage::SweepPointRecord>& points) {
  std::map<int, const storage::SweepPointRecord*> stored;
  for (const storage::SweepPointRecord& p : points) stored[p.point] = &p;
  const std::string self = "/v1/jobs/" + std::to_string(job.id);
  json params = json::array();
  for (const SweepParameter& p : spec.parameters) {
    params.push_back({{"name", p.axis.key},
                      {"kind", p.vehicle_field ? "vehicle" : "lto_option"},
                      {"unit", p.unit},
                      {"values", p.axis.values}});
  }
  json rows = json::array();
  int solved = 0;
  int failed = 0;
  const int total = spec.points();
  const bool budget = hasEnergyBudget(spec);
  for (int point = 0; point < total; ++point) {
    json row = {{"point", point}, {"values", sweepPointValues(spec, point)}};
    const auto it = stored.find(point);
    if (it == stored.end()) {
      row["state"] = "pending";
      row["lap_time_s"] = nullptr;
      if (budget) {
        row["energy_per_lap_kwh"] = nullptr;
        row["seconds_per_kwh"] = nullptr;
      }
      rows.push_back(std::move(row));
      continue;
    }
    const json summary = json::parse(it->second->summary, nullptr, false);
    const bool ok = it->second->state == "solved";
    solved += ok ? 1 : 0;
    failed += ok ? 0 : 1;
    row["state"] = it->second->state;
    row["lap_time_s"] = it->second->lap_time_s ? json(*it->second->lap_time_s) : json();
    row["s_per_unit"] = sweptSensitivities(spec, ok ? summary : json::object());
    if (budget) {
      // What the point's lap took (at most its budget) and d(lap time)/d(budget) there.
      row["energy_per_lap_kwh"] = ok ? summary.value("energy_per_lap_kwh", json()) : json();
      row["seconds_per_kwh"] = ok ? summary.value("seconds_per_kwh", json()) : json();
    }
    row["iterations"] = summary.value("iterations", json());
    row["nodes"] = summary.value("nodes", json());
    row["solve_time_s"] = summary.value("solve_time_s", json());
    row["warm_start"] = summary.value("warm_start", json());
    row["error"] = summary.value("message", json());
    row["part_job_id"] = it->second->part_job_id;
    row["links"] = {{"point", self + "/points/" + std::to_string(point)}};
    if (ok) row["links"]["raceline"] = self + "/points/" + std::to_string(point) + "/raceline";
    rows.push_back(std::move(row));
  }
  return {{"job_id", job.id},
          {"type", job.type},
          {"state", job.state},
          {"energy_budget", budget},
          {"track_id", job.track_id},
          {"vehicle_id", job.vehicle_id},
          {"params", params},
          {"total", total},
          {"solved", solved},
          {"failed", failed},
          {"pending", total - solved - failed},
          {"points", rows}};
}

std::string sweepTableCsv(const json& table) {
  std::vector<std::string> names;
  for (const json& p : table.at("params")) names.push_back(p.at("name").get<std::string>());
  std::ostringstream out;
  out << "point";
  for (const std::string& n : names) out << "," << n;
  out << ",state,lap_time_s";
  for (const std::string& n : names) out << ",s_per_unit:" << n;
  const bool budget = table.value("energy_budget", false);
  // The energy the lap used, beside the budget's own column when the budget is swept.
  if (budget) out << ",used:energy_per_lap_kwh,seconds_per_kwh";
  out << ",iterations,nodes,solve_time_s,warm_start,error\n";
  for (const json& row : table.at("points")) {
    out << row.at("point").get<int>();
    for (const std::string& n : names) out << "," << csvCell(row.at("values").at(n));
    out << "," << csvCell(row.at("state")) << "," << csvCell(row.at("lap_time_s"));
    for (const std::string& n : names) {
      out << ","
          << csvCell(row.contains("s_per_unit") ? row["s_per_unit"].value(n, json()) : json());
    }
    if (budget) {
      out << "," << csvCell(row.value("energy_per_lap_kwh", json())) << ","
          << csvCell(row.value("seconds_per_kwh", json()));
    }
    for (const char* key : {"iterations", "nodes", "solve_time_s", "warm_start", "error"}) {
      out << "," << csvCell(row.value(key, json()));
    }
    out << "\n";
  }
  return out.str();
}

json sweepSummaryJson(const json& table) {
  json best = nullptr;
  json failures = json::array();
  for (const json& row : table.at("points")) {
    if (row.at("state") == "solved") {
      if (best.is_null() ||
          row.at("lap_time_s").get<double>() < best.at("lap_time_s").get<double>())
        best = {{"point", row.at("point")},
                {"values", row.at("values")},
                {"lap_time_s", row.at("lap_time_s")}};
    } else if (row.at("state") == "failed" && failures.size() < 20) {
      failures.push_back({{"point", row.at("point")}, {"error", row.value("error", json())}});
    }
  }
  return {{"points", table.at("total")},  {"solved", table.at("solved")},
          {"failed", table.at("failed")}, {"pending", table.at("pending")},
          {"params", table.at("params")}, {"fastest", best},
          {"failures", failures}};
}

}  // namespace pitwall::api
