#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pitwall::regress {

// When a case counts as regressed (docs/regress.md). A lap time may grow by lap_time_rel of the
// baseline or lap_time_abs_s, whichever is larger; a solve may take solve_time_factor times the
// baseline plus solve_time_abs_s (solve times are noisy on shared machines: keep this loose).
// The race line's consistency figure (max_path_accel_excess, docs/lto.md) may grow by
// path_accel_excess_abs over the baseline, and never past path_accel_excess_max.
struct Tolerances {
  double lap_time_rel = 0.002;
  double lap_time_abs_s = 0.01;
  double solve_time_factor = 3.0;
  double solve_time_abs_s = 5.0;
  double path_accel_excess_abs = 0.01;
  double path_accel_excess_max = 0.02;
};

struct RegressCase {
  std::string name;                         // unique in the suite, e.g. "FSG/amz-gotthard"
  std::string track_path;                   // resolved
  std::optional<std::string> vehicle_path;  // resolved; none = the default car
  nlohmann::json lto_options = nlohmann::json::object();  // as POST /v1/jobs takes them
  std::optional<nlohmann::json> sim_options;              // run a sim on the race line too
  Tolerances tolerances;
};

struct Suite {
  std::string name;
  std::string path;
  std::vector<RegressCase> cases;
};

// Reads a suite file (docs/regress.md). Paths are relative to the suite's "data_dir" (itself
// relative to the suite file), which `data_dir_override` replaces. Throws std::runtime_error
// naming the file and the member at fault.
Suite loadSuite(const std::string& path, const std::optional<std::string>& data_dir_override);

// One case's outcome in one run.
struct CaseResult {
  std::string name;
  std::string status;  // "solved" or the LTO status / error kind
  // The model the LTO (and the sim's controller) planned with, "paper" | "car"; empty in records
  // written before it was recorded (those were the paper's).
  std::string model;
  std::optional<double> lap_time_s;
  std::optional<double> solve_time_s;
  std::optional<int> iterations;
  std::optional<double> max_path_accel_excess;
  std::optional<double> sim_lap_time_s;
  std::optional<std::int64_t> job_id;
  std::string error;
};

nlohmann::json toJson(const CaseResult& r);
CaseResult caseResultFromJson(const nlohmann::json& j);

// A finished run: its results by case name.
struct RunRecord {
  std::string label;  // "baseline FILE" or "run #12"
  std::string created_at;
  std::string solver_version;
  bool passed = true;  // as recorded by the run itself
  std::map<std::string, CaseResult> results;
};

// Baseline file: {"suite", "created_at", "solver_version", "cases": [CaseResult...]}.
RunRecord loadBaseline(const std::string& path);
void writeBaseline(const std::string& path, const Suite& suite, const RunRecord& run);

}  // namespace pitwall::regress
