// The commands that talk to a pitwall-server: submit, status, wait, fetch, jobs, compare
// (log and analysis: lap_commands.cpp).
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>

#include "clients/cli/command_line.hpp"
#include "clients/cli/job_option_flags.hpp"
#include "clients/cli/job_progress.hpp"
#include "clients/cli/remote_command_support.hpp"
#include "clients/cli/remote_commands.hpp"
#include "clients/cli/server_client.hpp"

namespace pitwall::cli {

namespace {

int exitForState(const nlohmann::json& job) {
  return job.at("state") == "succeeded" ? kExitOk : kExitNotSolved;
}

// The flags of submit: its own, and one per job option of the API's table.
std::vector<std::string> submitValueFlags() {
  std::vector<std::string> flags = {"server",          "token",   "type",       "track",
                                    "track-id",        "vehicle", "vehicle-id", "lto-job",
                                    "idempotency-key", "timeout", "name"};
  for (const std::string& f : jobOptionValueFlags()) flags.push_back(f);
  return flags;
}

std::vector<std::string> submitSwitches() {
  std::vector<std::string> flags = {"wait", "quiet"};
  for (const std::string& f : jobOptionSwitches()) flags.push_back(f);
  return flags;
}

}  // namespace

int runSubmitCommand(const std::vector<std::string>& args) {
  const CommandLine cl(args, submitValueFlags(), submitSwitches());
  if (!cl.positional().empty())
    throw UsageError("unexpected argument '" + cl.positional()[0] + "'");
  const std::string type = cl.option("type").value_or(cl.option("lto-job") ? "sim" : "lto");
  if (type != "lto" && type != "sim") throw UsageError("--type must be lto or sim");
  const nlohmann::json options = jobOptionsFromFlags(cl, type);
  const std::optional<int> timeout = cl.integer("timeout");
  return remote([&] {
    ServerClient client = connect(cl);
    nlohmann::json request = {{"type", type}, {"options", options}};
    if (type == "lto") {
      if (auto path = cl.option("track")) {
        const TrackUpload upload = client.uploadTrackFile(*path, cl.option("name").value_or(""));
        request["track_id"] = upload.track.at("id");
        std::cerr << "pitwall: "
                  << (upload.found_stored ? "found stored track " : "uploaded track ")
                  << upload.track.at("id") << " for " << *path << "\n";
      } else if (auto id = cl.integer("track-id")) {
        request["track_id"] = *id;
      } else {
        throw UsageError("submit needs --track FILE or --track-id N");
      }
    } else {
      const std::optional<int> lto = cl.integer("lto-job");
      if (!lto)
        throw UsageError("a sim job needs --lto-job N (the LTO job whose race line it follows)");
      request["lto_job_id"] = *lto;
    }
    if (auto path = cl.option("vehicle")) {
      const nlohmann::json vehicle = client.uploadVehicleFile(*path);
      request["vehicle_id"] = vehicle.at("id");
    } else if (auto id = cl.integer("vehicle-id")) {
      request["vehicle_id"] = *id;
    }
    nlohmann::json job =
        client.postJson("/v1/jobs", request, cl.option("idempotency-key").value_or(""));
    std::cerr << "pitwall: job " << job.at("id") << " " << job.at("state").get<std::string>()
              << " (" << client.baseUrl() << "/v1/jobs/" << job.at("id") << ")\n";
    if (!cl.flag("wait")) {
      std::cout << jobSummary(job).dump() << std::endl;
      return static_cast<int>(kExitOk);
    }
    job = waitForJob(client, job.at("id").get<std::int64_t>(),
                     timeout ? std::optional(std::chrono::seconds(*timeout)) : std::nullopt,
                     cl.flag("quiet"));
    std::cout << jobSummary(job).dump() << std::endl;
    return exitForState(job);
  });
}

int runStatusCommand(const std::vector<std::string>& args) {
  const CommandLine cl(args, {"server", "token"});
  const std::int64_t id = jobIdArgument(cl, "status");
  return remote([&] {
    ServerClient client = connect(cl);
    const nlohmann::json job = client.getJson("/v1/jobs/" + std::to_string(id));
    nlohmann::json summary = jobSummary(job);
    summary["progress"] = job.at("progress");
    summary["attempts"] = job.at("attempts");
    std::cout << summary.dump() << std::endl;
    return static_cast<int>(kExitOk);
  });
}

int runWaitCommand(const std::vector<std::string>& args) {
  const CommandLine cl(args, {"server", "token", "timeout"}, {"quiet"});
  const std::int64_t id = jobIdArgument(cl, "wait");
  const std::optional<int> timeout = cl.integer("timeout");
  if (timeout && *timeout <= 0) throw UsageError("--timeout must be positive (s)");
  return remote([&] {
    ServerClient client = connect(cl);
    const nlohmann::json job = waitForJob(
        client, id, timeout ? std::optional(std::chrono::seconds(*timeout)) : std::nullopt,
        cl.flag("quiet"));
    std::cout << jobSummary(job).dump() << std::endl;
    return exitForState(job);
  });
}

int runFetchCommand(const std::vector<std::string>& args) {
  const CommandLine cl(args, {"server", "token", "format", "out", "track-id", "vehicle-id"});
  const std::string format = cl.option("format").value_or("tum");
  if (format != "tum" && format != "csv" && format != "json") {
    throw UsageError("--format must be tum, csv or json");
  }
  const std::string out = cl.required("out");
  std::string path;
  if (auto track = cl.integer("track-id")) {
    if (!cl.positional().empty()) throw UsageError("give a JOB id or --track-id, not both");
    path = "/v1/tracks/" + std::to_string(*track) + "/raceline?format=" + format;
    if (auto vehicle = cl.integer("vehicle-id")) path += "&vehicle_id=" + std::to_string(*vehicle);
  } else {
    path = "/v1/jobs/" + std::to_string(jobIdArgument(cl, "fetch")) + "/raceline?format=" + format;
  }
  return remote([&] {
    ServerClient client = connect(cl);
    const HttpReply reply = client.get(path);
    writeAtomically(out, reply.body);
    nlohmann::json line = {
        {"status", "ok"}, {"out", out}, {"format", format}, {"bytes", reply.body.size()}};
    const auto header = [&](const char* name) -> std::optional<std::string> {
      const auto it = reply.headers.find(name);
      return it == reply.headers.end() ? std::nullopt : std::optional(it->second);
    };
    // Typed as the API's JSON types them: the job id a number, deployed a boolean.
    if (auto id = header("X-Pitwall-Job-Id")) line["job_id"] = std::stoll(*id);
    if (auto sha = header("X-Content-SHA256")) line["sha256"] = *sha;
    if (auto version = header("X-Pitwall-Solver-Version")) line["solver_version"] = *version;
    const std::optional<std::string> deployed = header("X-Pitwall-Deployed");
    if (deployed) line["deployed"] = *deployed == "true";
    int exit_code = kExitOk;
    if (cl.integer("track-id") && deployed && *deployed != "true") {
      // The car gets a line either way; whoever fetched for it must know it is not a pinned one.
      std::cerr << "pitwall: warning: nothing is deployed for track " << *cl.integer("track-id")
                << "; wrote the newest succeeded race line (job "
                << line.value("job_id", std::int64_t{0})
                << "). Pin one with POST /v1/tracks/{id}/deployment (exit 7)\n";
      line["warning"] = "nothing deployed";
      exit_code = kExitNotDeployed;
    }
    std::cout << line.dump() << std::endl;
    return exit_code;
  });
}

int runJobsCommand(const std::vector<std::string>& args) {
  const CommandLine cl(args,
                       {"server", "token", "state", "type", "track-id", "vehicle-id", "limit"});
  if (!cl.positional().empty())
    throw UsageError("unexpected argument '" + cl.positional()[0] + "'");
  std::string query = "?limit=" + std::to_string(cl.integer("limit").value_or(20));
  if (auto v = cl.option("state")) query += "&state=" + *v;
  if (auto v = cl.option("type")) query += "&type=" + *v;
  if (auto v = cl.integer("track-id")) query += "&track_id=" + std::to_string(*v);
  if (auto v = cl.integer("vehicle-id")) query += "&vehicle_id=" + std::to_string(*v);
  return remote([&] {
    ServerClient client = connect(cl);
    const nlohmann::json page = client.getJson("/v1/jobs" + query);
    nlohmann::json items = nlohmann::json::array();
    std::fprintf(stderr, "%6s  %-4s  %-9s  %5s  %7s  %10s  %s\n", "id", "type", "state", "track",
                 "vehicle", "lap s", "created");
    for (const nlohmann::json& job : page.at("items")) {
      const nlohmann::json s = jobSummary(job);
      std::string lap = "-";
      if (s.contains("lap_time_s")) {
        lap = std::to_string(s.at("lap_time_s").get<double>()).substr(0, 8);
      } else if (s.contains("lap_times_s") && !s.at("lap_times_s").empty()) {
        lap = std::to_string(s.at("lap_times_s").back().get<double>()).substr(0, 8);
      }
      std::fprintf(stderr, "%6lld  %-4s  %-9s  %5lld  %7lld  %10s  %s\n",
                   static_cast<long long>(job.at("id").get<std::int64_t>()),
                   job.at("type").get<std::string>().c_str(),
                   job.at("state").get<std::string>().c_str(),
                   static_cast<long long>(job.at("track_id").get<std::int64_t>()),
                   static_cast<long long>(job.at("vehicle_id").get<std::int64_t>()), lap.c_str(),
                   job.at("created_at").get<std::string>().c_str());
      items.push_back(s);
    }
    std::cout << nlohmann::json{{"items", items}, {"next_cursor", page.at("next_cursor")}}.dump()
              << std::endl;
    return static_cast<int>(kExitOk);
  });
}

int runCompareCommand(const std::vector<std::string>& args) {
  const CommandLine cl(args, {"server", "token", "sectors", "sector-starts", "lap-a", "lap-b"});
  if (cl.positional().size() != 2) {
    throw UsageError("compare needs two job ids (LTO or sim): JOB_A JOB_B");
  }
  const std::int64_t a = jobId(cl.positional()[0]);
  const std::int64_t b = jobId(cl.positional()[1]);
  const std::string query = "/v1/compare?a=" + std::to_string(a) + "&b=" + std::to_string(b) +
                            queryFromFlags(cl, {{"sectors", "sectors"},
                                                {"sector-starts", "sector_starts"},
                                                {"lap-a", "lap_a"},
                                                {"lap-b", "lap_b"}});
  return remote([&] {
    ServerClient client = connect(cl);
    const nlohmann::json c = client.getJson(query);
    const double delta = c.at("delta_s").get<double>();
    // The table on stdout for a person, the JSON as its last line for a script.
    const auto side = [](const char* name, const nlohmann::json& s) {
      std::string lap = s.value("type", std::string("lto")) == "sim"
                            ? " lap " + std::to_string(s.value("lap", 1))
                            : std::string();
      std::printf("%s  %s job %lld%s: %.3f s\n", name, s.value("type", std::string("lto")).c_str(),
                  static_cast<long long>(s.at("job_id").get<std::int64_t>()), lap.c_str(),
                  s.at("lap_time_s").get<double>());
    };
    side("A", c.at("a"));
    side("B", c.at("b"));
    std::printf("delta B - A: %+.3f s (%s)\n", delta,
                delta < 0   ? "B faster"
                : delta > 0 ? "A faster"
                            : "equal");
    for (const nlohmann::json& d : c.at("differences")) {
      std::printf("differs: %s %s -> %s\n", d.at("name").get<std::string>().c_str(),
                  d.at("a").dump().c_str(), d.at("b").dump().c_str());
    }
    std::printf("%d sectors (%s):\n", c.at("sector_count").get<int>(),
                c.at("sector_source").get<std::string>().c_str());
    std::printf(
        "  sector     name        s [m]          A [s]    B [s]  B - A [s]  min A/B [m/s]\n");
    for (const nlohmann::json& d : c.at("sectors")) {
      std::printf("  sector %2d  %-9s %6.1f-%6.1f  %7.3f  %7.3f  %+9.3f  %5.1f / %5.1f\n",
                  d.at("number").get<int>(), d.at("name").get<std::string>().c_str(),
                  d.at("s_start_m").get<double>(), d.at("s_end_m").get<double>(),
                  d.at("time_a_s").get<double>(), d.at("time_b_s").get<double>(),
                  d.at("delta_s").get<double>(), d.at("a").at("v_min_mps").get<double>(),
                  d.at("b").at("v_min_mps").get<double>());
    }
    std::cout << nlohmann::json{{"status", "ok"},
                                {"a", c.at("a")},
                                {"b", c.at("b")},
                                {"delta_s", delta},
                                {"differences", c.at("differences")},
                                {"sector_source", c.at("sector_source")},
                                {"sectors", c.at("sectors")},
                                {"largest_sectors", c.at("largest_sectors")}}
                     .dump()
              << std::endl;
    return static_cast<int>(kExitOk);
  });
}

}  // namespace pitwall::cli
