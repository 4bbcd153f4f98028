// The commands on a driven lap, against a pitwall-server: log (a sim job's log) and analysis
// (GET /v1/jobs/{id}/analysis as a table).
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "clients/cli/remote_command_support.hpp"
#include "clients/cli/remote_commands.hpp"

namespace pitwall::cli {

namespace {

double number(const nlohmann::json& object, const char* key) {
  const auto it = object.find(key);
  return it != object.end() && it->is_number() ? it->get<double>() : 0.0;
}

void printLaps(const nlohmann::json& analysis) {
  const bool sim = analysis.at("kind") != "lto";
  const nlohmann::json& summary = analysis.at("summary");
  std::printf("%s job %lld", analysis.at("kind").get<std::string>().c_str(),
              static_cast<long long>(analysis.at("job_id").get<std::int64_t>()));
  if (sim) {
    std::printf(" on LTO job %lld (plan %.3f s)",
                static_cast<long long>(analysis.at("plan_job_id").get<std::int64_t>()),
                number(summary, "plan_lap_time_s"));
  }
  std::printf(", track %lld, vehicle %lld: %s\n",
              static_cast<long long>(analysis.at("track_id").get<std::int64_t>()),
              static_cast<long long>(analysis.at("vehicle_id").get<std::int64_t>()),
              summary.value("message", summary.value("status", std::string())).c_str());
  if (sim) {
    const nlohmann::json solve = summary.value("solve_ms", nlohmann::json::object());
    std::printf("plant %s, edge excess %.3f m, solve ms median %.2f / p99 %.2f / max %.2f\n",
                summary.value("plant", std::string("?")).c_str(),
                number(summary, "max_track_violation_m"), number(solve, "median"),
                number(solve, "p99"), number(solve, "max"));
  }
  std::printf("  lap    time [s]  gap to plan [s]  gap [%%]  deadline misses  max |n| [m]  done\n");
  const int chosen = analysis.at("lap").get<int>();
  for (const nlohmann::json& lap : analysis.at("laps")) {
    const int n = lap.at("lap").get<int>();
    std::printf("%s %3d  %10.3f  %+15.3f  %+7.2f  %15d  %11.2f  %s\n", n == chosen ? "*" : " ", n,
                number(lap, "lap_time_s"), number(lap, "gap_to_plan_s"),
                number(lap, "gap_to_plan_pct"), lap.value("deadline_misses", 0),
                number(lap, "max_abs_n_m"), lap.value("complete", false) ? "yes" : "no");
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
    std::printf("  %6d  %-9s  %6.1f-%6.1f  %8.3f", s.at("number").get<int>(),
                s.at("name").get<std::string>().c_str(), number(s, "s_start_m"),
                number(s, "s_end_m"), number(s, "time_s"));
    if (against_plan) {
      std::printf("  %8.3f  %+9.3f", number(s.value("plan", nlohmann::json::object()), "time_s"),
                  number(s, "delta_s"));
    }
    std::printf("  %5.1f / %5.1f / %5.1f\n", number(s, "v_entry_mps"), number(s, "v_min_mps"),
                number(s, "v_exit_mps"));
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
