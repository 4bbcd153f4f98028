// `pitwall sweep`: a sweep job on a pitwall-server, followed to its end, its table printed.
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "clients/cli/command_line.hpp"
#include "clients/cli/job_option_flags.hpp"
#include "clients/cli/job_progress.hpp"
#include "clients/cli/remote_command_support.hpp"
#include "clients/cli/remote_commands.hpp"
#include "clients/cli/server_client.hpp"
#include "solver/lto/sweep_plan.hpp"

namespace pitwall::cli {

namespace {

std::vector<std::string> sweepValueFlags() {
  std::vector<std::string> flags = {"server",  "token",      "track",          "track-id",
                                    "vehicle", "vehicle-id", "param",          "csv",
                                    "timeout", "name",       "idempotency-key"};
  for (const std::string& f : jobOptionValueFlags()) flags.push_back(f);
  return flags;
}

std::vector<std::string> sweepSwitches() {
  std::vector<std::string> flags = {"quiet"};
  for (const std::string& f : jobOptionSwitches()) flags.push_back(f);
  return flags;
}

nlohmann::json paramsFromFlags(const CommandLine& cl) {
  const std::vector<std::string> specs = cl.options("param");
  if (specs.empty() || specs.size() > 2) {
    throw UsageError("sweep needs one or two --param KEY=FROM:TO:POINTS (mass_kg=150:250:11)");
  }
  nlohmann::json params = nlohmann::json::array();
  for (const std::string& spec : specs) {
    try {
      const SweepAxis axis = parseSweepAxis(spec);
      params.push_back({{"name", axis.key},
                        {"from", axis.values.front()},
                        {"to", axis.values.back()},
                        {"points", axis.values.size()}});
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--param ") + e.what());
    }
  }
  return params;
}

// The table for a person: one line per point.
void printTable(const nlohmann::json& table) {
  std::vector<std::string> names;
  for (const nlohmann::json& p : table.at("params")) names.push_back(p.at("name"));
  std::printf("%6s", "point");
  for (const std::string& n : names) std::printf("  %14s", n.c_str());
  std::printf("  %8s  %11s", "state", "lap s");
  for (const std::string& n : names) std::printf("  %18s", ("dT/d " + n).c_str());
  std::printf("\n");
  for (const nlohmann::json& row : table.at("points")) {
    std::printf("%6d", row.at("point").get<int>());
    for (const std::string& n : names)
      std::printf("  %14.6g", row.at("values").at(n).get<double>());
    std::printf("  %8s", row.at("state").get<std::string>().c_str());
    if (row.at("lap_time_s").is_number()) {
      std::printf("  %11.4f", row.at("lap_time_s").get<double>());
    } else {
      std::printf("  %11s", "-");
    }
    for (const std::string& n : names) {
      const nlohmann::json v =
          row.contains("s_per_unit") ? row.at("s_per_unit").value(n, nlohmann::json()) : nullptr;
      if (v.is_number()) {
        std::printf("  %18.6g", v.get<double>());
      } else {
        std::printf("  %18s", "-");
      }
    }
    std::printf("\n");
  }
  std::fflush(stdout);
}

}  // namespace

int runSweepCommand(const std::vector<std::string>& args) {
  const CommandLine cl(args, sweepValueFlags(), sweepSwitches());
  if (!cl.positional().empty())
    throw UsageError("unexpected argument '" + cl.positional()[0] + "'");
  nlohmann::json options = jobOptionsFromFlags(cl, "lto");
  options["params"] = paramsFromFlags(cl);
  const std::optional<int> timeout = cl.integer("timeout");
  if (timeout && *timeout <= 0) throw UsageError("--timeout must be positive (s)");
  return remote([&] {
    ServerClient client = connect(cl);
    nlohmann::json request = {{"type", "sweep"}, {"options", options}};
    if (auto path = cl.option("track")) {
      const TrackUpload upload = client.uploadTrackFile(*path, cl.option("name").value_or(""));
      request["track_id"] = upload.track.at("id");
    } else if (auto id = cl.integer("track-id")) {
      request["track_id"] = *id;
    } else {
      throw UsageError("sweep needs --track FILE or --track-id N");
    }
    if (auto path = cl.option("vehicle")) {
      request["vehicle_id"] = client.uploadVehicleFile(*path).at("id");
    } else if (auto id = cl.integer("vehicle-id")) {
      request["vehicle_id"] = *id;
    }
    const nlohmann::json created =
        client.postJson("/v1/jobs", request, cl.option("idempotency-key").value_or(""));
    const std::int64_t id = created.at("id").get<std::int64_t>();
    std::cerr << "pitwall: sweep job " << id << " " << created.at("state").get<std::string>()
              << " (" << client.baseUrl() << "/v1/jobs/" << id << ")\n";
    const nlohmann::json job = waitForJob(
        client, id, timeout ? std::optional(std::chrono::seconds(*timeout)) : std::nullopt,
        cl.flag("quiet"));
    const std::string result = "/v1/jobs/" + std::to_string(id) + "/result";
    const nlohmann::json table = client.getJson(result);
    printTable(table);
    nlohmann::json line = jobSummary(job);
    for (const char* key : {"total", "solved", "failed", "pending"}) line[key] = table.at(key);
    if (job.at("result").is_object())
      line["fastest"] = job.at("result").value("fastest", nlohmann::json());
    if (auto csv = cl.option("csv")) {
      writeAtomically(*csv, client.get(result + "?format=csv").body);
      line["csv"] = *csv;
    }
    std::cout << line.dump() << std::endl;
    return job.at("state") == "succeeded" ? static_cast<int>(kExitOk)
                                          : static_cast<int>(kExitNotSolved);
  });
}

}  // namespace pitwall::cli
