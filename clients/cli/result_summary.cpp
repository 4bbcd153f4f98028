#include "clients/cli/result_summary.hpp"

#include <cstdio>

namespace pitwall::cli {

namespace {

std::string fixed(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

double number(const nlohmann::json& j, const char* key, double fallback = 0.0) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

}  // namespace

std::string ltoResultLine(const nlohmann::json& r) {
  const std::string status = r.value("status", "");
  std::string line;
  if (r.contains("lap_time_s") && r.at("lap_time_s").is_number() && status == "solved") {
    line = "lap " + fixed(number(r, "lap_time_s"), 3) + " s";
  } else {
    line = "not solved (" + status + ")";
  }
  line += ", " + r.value("scheme", std::string("?")) + ", " + std::to_string(r.value("nodes", 0)) +
          " nodes";
  const int refinements = r.value("refinements", 0);
  if (refinements > 0) {
    line += " after " + std::to_string(refinements) + " refinement" + (refinements > 1 ? "s" : "");
  }
  line += ", " + std::to_string(r.value("iterations", 0)) + " Ipopt iterations in " +
          fixed(number(r, "solve_time_s"), 2) + " s";
  if (status == "solved" && r.contains("objective") && r.at("objective").is_number()) {
    line += " (objective " + fixed(number(r, "objective"), 3) +
            ": the lap time plus the input-rate and slip regularisation)";
  }
  if (r.contains("message") && r.at("message").is_string() && status != "solved") {
    line += ": " + r.at("message").get<std::string>();
  }
  return line;
}

std::string sensitivityTable(const nlohmann::json& r) {
  const auto it = r.find("sensitivities");
  if (it == r.end() || !it->is_object()) {
    return "no lap-time sensitivities (the solve did not converge)\n";
  }
  if (!it->contains("parameters")) {
    return "no lap-time sensitivities: " + it->value("error", std::string("?")) + "\n";
  }
  std::string text = "lap-time sensitivities (largest effect of 1% first):\n";
  char row[160];
  std::snprintf(row, sizeof row, "  %-38s %14s %-10s %14s %14s\n", "parameter", "value", "unit",
                "s per unit", "s per 1%");
  text += row;
  for (const nlohmann::json& p : it->at("parameters")) {
    const nlohmann::json& percent = p.value("s_per_percent", nlohmann::json());
    char per_percent[32] = "-";
    if (percent.is_number()) {
      std::snprintf(per_percent, sizeof per_percent, "%.3e", percent.get<double>());
    }
    std::snprintf(row, sizeof row, "  %-38s %14.6g %-10s %14.4e %14s\n",
                  p.value("key", std::string("?")).c_str(), number(p, "value"),
                  p.value("unit", std::string("?")).c_str(), number(p, "s_per_unit"), per_percent);
    text += row;
  }
  const nlohmann::json absent = it->value("not_in_model", nlohmann::json::array());
  if (!absent.empty()) {
    text += "  not in this model:";
    for (const nlohmann::json& key : absent) text += " " + key.get<std::string>();
    text += "\n";
  }
  return text;
}

std::string simResultLine(const nlohmann::json& r) {
  const nlohmann::json laps = r.value("lap_times_s", nlohmann::json::array());
  const double lto = number(r, "lto_lap_time_s");
  std::string line = r.value("status", std::string("?")) + " " + std::to_string(laps.size()) +
                     " lap" + (laps.size() == 1 ? "" : "s") + " on the " +
                     r.value("plant", std::string("?")) + " plant";
  if (!laps.empty()) {
    std::string times, gaps;
    for (const nlohmann::json& lap : laps) {
      if (!lap.is_number()) continue;
      const double t = lap.get<double>();
      times += (times.empty() ? "" : ", ") + fixed(t, 3);
      if (lto > 0.0) {
        const double gap = 100.0 * (t - lto) / lto;
        gaps += (gaps.empty() ? "" : ", ") + std::string(gap >= 0 ? "+" : "") + fixed(gap, 1) + "%";
      }
    }
    line += ": " + times + " s";
    if (lto > 0.0) line += " (LTO " + fixed(lto, 3) + " s: " + gaps + ")";
  }
  if (r.contains("solve_ms") && r.at("solve_ms").is_object()) {
    const nlohmann::json& ms = r.at("solve_ms");
    line += "; solve median " + fixed(number(ms, "median"), 2) + " ms, p99 " +
            fixed(number(ms, "p99"), 2) + " ms, max " + fixed(number(ms, "max"), 2) + " ms, " +
            std::to_string(r.value("deadline_misses", 0)) + " deadline misses";
  }
  line += "; largest edge excess " + fixed(number(r, "max_track_violation_m"), 3) + " m";
  if (r.value("status", "") != "completed" && r.contains("message") &&
      r.at("message").is_string()) {
    line += ": " + r.at("message").get<std::string>();
  }
  return line;
}

std::string identificationTable(const nlohmann::json& identification) {
  char row[160];
  std::snprintf(row, sizeof row, "identified from %d rows (%.0f independent):\n",
                identification.value("samples", 0), number(identification, "effective_samples"));
  std::string text = row;
  std::snprintf(row, sizeof row, "  %-14s %10s %10s %8s %22s\n", "parameter", "file", "identified",
                "change", "95% interval");
  text += row;
  for (const nlohmann::json& p : identification.at("parameters")) {
    const double nominal = number(p, "nominal");
    const double value = number(p, "value");
    const nlohmann::json& ci = p.at("ci95");
    std::snprintf(row, sizeof row, "  %-14s %10.4g %10.4g %+7.2f%% [%10.4g, %10.4g]\n",
                  p.value("key", std::string("?")).c_str(), nominal, value,
                  100.0 * (value / nominal - 1.0), ci.at(0).get<double>(), ci.at(1).get<double>());
    text += row;
  }
  std::snprintf(row, sizeof row, "  residual rms   %10s %10s\n", "file", "identified");
  text += row;
  for (const nlohmann::json& c : identification.at("residuals")) {
    std::snprintf(row, sizeof row, "  %-14s %10.4g %10.4g\n",
                  c.value("name", std::string("?")).c_str(), number(c, "rms_nominal"),
                  number(c, "rms_identified"));
    text += row;
  }
  return text;
}

std::string jobOutcomeLine(const nlohmann::json& job) {
  std::string line =
      "job " + std::to_string(job.value("id", 0)) + " " + job.value("state", std::string("?"));
  const nlohmann::json& result = job.contains("result") ? job.at("result") : nlohmann::json();
  if (result.is_object()) {
    line += ": " + (job.value("type", "") == "lto" ? ltoResultLine(result) : simResultLine(result));
  } else if (job.contains("error") && job.at("error").is_string()) {
    line += ": " + job.at("error").get<std::string>();
  }
  return line;
}

}  // namespace pitwall::cli
