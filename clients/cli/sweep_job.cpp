#include "clients/cli/sweep_job.hpp"

#include <cstdio>
#include <iostream>

#include "clients/cli/job_option_flags.hpp"
#include "clients/cli/job_progress.hpp"
#include "clients/cli/remote_command_support.hpp"
#include "clients/cli/server_client.hpp"

namespace pitwall::cli {

namespace {

void printNumber(const nlohmann::json& v, const char* format, int width) {
  if (v.is_number()) {
    std::printf(format, v.get<double>());
  } else {
    std::printf("  %*s", width, "-");
  }
}

// The table for a person: one line per point; with an energy budget, the energy the lap used and
// the budget's seconds per kWh.
void printTable(const nlohmann::json& table) {
  std::vector<std::string> names;
  for (const nlohmann::json& p : table.at("params")) names.push_back(p.at("name"));
  const bool budget = table.value("energy_budget", false);
  std::printf("%6s", "point");
  for (const std::string& n : names) std::printf("  %18s", n.c_str());
  std::printf("  %8s  %11s", "state", "lap s");
  for (const std::string& n : names) std::printf("  %18s", ("dT/d " + n).c_str());
  if (budget) std::printf("  %10s  %11s", "used kWh", "s per kWh");
  std::printf("\n");
  for (const nlohmann::json& row : table.at("points")) {
    std::printf("%6d", row.at("point").get<int>());
    for (const std::string& n : names) {
      std::printf("  %18.6g", row.at("values").at(n).get<double>());
    }
    std::printf("  %8s", row.at("state").get<std::string>().c_str());
    printNumber(row.at("lap_time_s"), "  %11.4f", 11);
    for (const std::string& n : names) {
      printNumber(row.contains("s_per_unit") ? row.at("s_per_unit").value(n, nlohmann::json())
                                             : nlohmann::json(),
                  "  %18.6g", 18);
    }
    if (budget) {
      printNumber(row.value("energy_per_lap_kwh", nlohmann::json()), "  %10.5f", 10);
      printNumber(row.value("seconds_per_kwh", nlohmann::json()), "  %11.4f", 11);
    }
    std::printf("\n");
  }
  std::fflush(stdout);
}

}  // namespace

std::vector<std::string> sweepJobValueFlags(const std::vector<std::string>& own) {
  std::vector<std::string> flags = {"server",  "token",          "track", "track-id",
                                    "vehicle", "vehicle-id",     "csv",   "timeout",
                                    "name",    "idempotency-key"};
  for (const std::string& f : own) flags.push_back(f);
  for (const std::string& f : jobOptionValueFlags()) flags.push_back(f);
  return flags;
}

std::vector<std::string> sweepJobSwitches() {
  std::vector<std::string> flags = {"quiet"};
  for (const std::string& f : jobOptionSwitches()) flags.push_back(f);
  return flags;
}

int runSweepJob(const CommandLine& cl, const std::string& type, const nlohmann::json& options) {
  const std::optional<int> timeout = cl.integer("timeout");
  if (timeout && *timeout <= 0) throw UsageError("--timeout must be positive (s)");
  return remote([&] {
    ServerClient client = connect(cl);
    nlohmann::json request = {{"type", type}, {"options", options}};
    if (auto path = cl.option("track")) {
      const TrackUpload upload = client.uploadTrackFile(*path, cl.option("name").value_or(""));
      request["track_id"] = upload.track.at("id");
    } else if (auto id = cl.integer("track-id")) {
      request["track_id"] = *id;
    } else {
      throw UsageError(type + " needs --track FILE or --track-id N");
    }
    if (auto path = cl.option("vehicle")) {
      request["vehicle_id"] = client.uploadVehicleFile(*path).at("id");
    } else if (auto id = cl.integer("vehicle-id")) {
      request["vehicle_id"] = *id;
    }
    const nlohmann::json created =
        client.postJson("/v1/jobs", request, cl.option("idempotency-key").value_or(""));
    const std::int64_t id = created.at("id").get<std::int64_t>();
    std::cerr << "pitwall: " << type << " job " << id << " "
              << created.at("state").get<std::string>() << " (" << client.baseUrl() << "/v1/jobs/"
              << id << ")\n";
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
