// The commands on a driven lap, against a pitwall-server: log (a sim job's log) and analysis
// (GET /v1/jobs/{id}/analysis as a table).
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>

#include "clients/cli/remote_command_support.hpp"
#include "clients/cli/remote_commands.hpp"

namespace pitwall::cli {

namespace {

// The number at `key` in `format` (one conversion), or "-" where the analysis has none: an LTO's
// lap has no deadline misses, a sector of an unfinished lap no time, an LTO's sector no plan.
std::string cell(const nlohmann::json& object, const char* key, const char* format) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number()) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, it->get<double>());
  return buffer;
}

void printLaps(const nlohmann::json& analysis) {
  const bool sim = analysis.at("kind") != "lto";
  const nlohmann::json& summary = analysis.at("summary");
  std::printf("%s job %lld", analysis.at("kind").get<std::string>().c_str(),
              static_cast<long long>(analysis.at("job_id").get<std::int64_t>()));
  if (sim) {
    std::printf(" on LTO job %lld (plan %s s)",
                static_cast<long long>(analysis.at("plan_job_id").get<std::int64_t>()),
                cell(summary, "plan_lap_time_s", "%.3f").c_str());
  }
  std::printf(", track %lld, vehicle %lld: %s\n",
              static_cast<long long>(analysis.at("track_id").get<std::int64_t>()),
              static_cast<long long>(analysis.at("vehicle_id").get<std::int64_t>()),
              summary.value("message", summary.value("status", std::string())).c_str());
  if (sim) {
    const nlohmann::json solve = summary.value("solve_ms", nlohmann::json::object());
    std::printf("plant %s, edge excess %s m, solve ms median %s / p99 %s / max %s\n",
                summary.value("plant", std::string("-")).c_str(),
                cell(summary, "max_track_violation_m", "%.3f").c_str(),
                cell(solve, "median", "%.2f").c_str(), cell(solve, "p99", "%.2f").c_str(),
                cell(solve, "max", "%.2f").c_str());
  }
  std::printf("  lap    time [s]  gap to plan [s]  gap [%%]  deadline misses  max |n| [m]  done\n");
  const int chosen = analysis.at("lap").get<int>();
  for (const nlohmann::json& lap : analysis.at("laps")) {
    const int n = lap.at("lap").get<int>();
    std::printf(
        "%s %3d  %10s  %15s  %7s  %15s  %11s  %s\n", n == chosen ? "*" : " ", n,
        cell(lap, "lap_time_s", "%.3f").c_str(), cell(lap, "gap_to_plan_s", "%+.3f").c_str(),
        cell(lap, "gap_to_plan_pct", "%+.2f").c_str(), cell(lap, "deadline_misses", "%.0f").c_str(),
        cell(lap, "max_abs_n_m", "%.2f").c_str(), lap.value("complete", false) ? "yes" : "no");
  }
}

void printSectors(const nlohmann::json& analysis) {
  const bool against_plan = analysis.at("kind") != "lto";
  const nlohmann::json& sectors = analysis.at("sectors");
  std::printf("sectors of lap %d (%s)%s:\n", analysis.at("lap").get<int>(),
              sectors.at("source").get<std::string>().c_str(),
              against_plan ? ", against the plan" : "");
  std::printf("  sector  name       s [m]          time [s]%s  v entry/min/exit [m/s]\n",
              against_plan ? "  plan [s]  delta [s]" : "");
  for (const nlohmann::json& s : sectors.at("items")) {
    std::printf("  %6d  %-9s  %6.1f-%6.1f  %8s", s.at("number").get<int>(),
                s.at("name").get<std::string>().c_str(), s.at("s_start_m").get<double>(),
                s.at("s_end_m").get<double>(), cell(s, "time_s", "%.3f").c_str());
    if (against_plan) {
      std::printf("  %8s  %9s",
                  cell(s.value("plan", nlohmann::json::object()), "time_s", "%.3f").c_str(),
                  cell(s, "delta_s", "%+.3f").c_str());
    }
    std::printf("  %5s / %5s / %5s\n", cell(s, "v_entry_mps", "%.1f").c_str(),
                cell(s, "v_min_mps", "%.1f").c_str(), cell(s, "v_exit_mps", "%.1f").c_str());
  }
}

}  // namespace

int runLogCommand(const std::vector<std::string>& args) {
  const CommandLine cl(args, {"server", "token", "out"});
  const std::int64_t id = jobIdArgument(cl, "log");
  const std::optional<std::string> out = cl.option("out");
  return remote([&] {
    ServerClient client = connect(cl);
    // The server refuses an LTO job ("logs are for sim jobs") and an unknown id by name.
    const HttpReply reply = client.get("/v1/jobs/" + std::to_string(id) + "/log");
    if (!out) {
      std::cout << reply.body << std::flush;
      return static_cast<int>(kExitOk);
    }
    writeAtomically(*out, reply.body);
    const auto rows = std::count(reply.body.begin(), reply.body.end(), '\n');
    std::cout << nlohmann::json{{"status", "ok"},
                                {"job_id", id},
                                {"out", *out},
                                {"bytes", reply.body.size()},
                                {"rows", rows > 0 ? rows - 1 : 0}}
                     .dump()
              << std::endl;
    return static_cast<int>(kExitOk);
  });
}

int runAnalysisCommand(const std::vector<std::string>& args) {
  const CommandLine cl(args, {"server", "token", "lap", "sectors", "sector-starts"}, {"json"});
  const std::int64_t id = jobIdArgument(cl, "analysis");
  std::string query = queryFromFlags(
      cl, {{"lap", "lap"}, {"sectors", "sectors"}, {"sector-starts", "sector_starts"}});
  if (!query.empty()) query[0] = '?';
  return remote([&] {
    ServerClient client = connect(cl);
    const nlohmann::json analysis =
        client.getJson("/v1/jobs/" + std::to_string(id) + "/analysis" + query);
    if (cl.flag("json")) {
      std::cout << analysis.dump() << std::endl;
      return static_cast<int>(kExitOk);
    }
    printLaps(analysis);
    printSectors(analysis);
    // The tables for a person; for a script the summary as the last line (--json: everything,
    // the channels over s and the g-g diagram too).
    nlohmann::json line = {{"status", "ok"}};
    for (const char* key :
         {"kind", "job_id", "plan_job_id", "track_id", "vehicle_id", "lap", "laps", "summary"}) {
      if (analysis.contains(key)) line[key] = analysis.at(key);
    }
    line["sectors"] = analysis.at("sectors").at("items");
    std::cout << line.dump() << std::endl;
    return static_cast<int>(kExitOk);
  });
}

}  // namespace pitwall::cli
