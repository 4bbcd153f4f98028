// `pitwall identify-job`: what `pitwall identify` does, on a pitwall-server. The driven lap's log
// is uploaded (POST /v1/logs) or a stored one named, an identify job queued for it (POST
// /v1/jobs), and with --wait the job is followed to its end: the identified values with their
// intervals are printed, and the identified car and the race line solved for it are fetched.
#include <iostream>

#include "clients/cli/job_progress.hpp"
#include "clients/cli/remote_command_support.hpp"
#include "clients/cli/remote_commands.hpp"
#include "clients/cli/result_summary.hpp"
#include "clients/cli/server_client.hpp"

namespace pitwall::cli {

namespace {

// The stored log the job identifies from: --log FILE uploaded, or --log-id N.
std::int64_t logIdFromFlags(const CommandLine& cl, ServerClient& client) {
  if (auto id = cl.integer("log-id")) return *id;
  const std::string path = *cl.option("log");
  const nlohmann::json log = client.uploadLogFile(path, cl.option("log-name").value_or(""));
  const nlohmann::json& facts = log.at("facts");
  std::cerr << "pitwall: uploaded log " << log.at("id") << " for " << path << " ("
            << facts.value("rows", 0) << " rows, " << facts.value("time_first_s", 0.0) << " s to "
            << facts.value("time_last_s", 0.0) << " s)\n";
  return log.at("id").get<std::int64_t>();
}

std::int64_t trackIdFromFlags(const CommandLine& cl, ServerClient& client) {
  if (auto id = cl.integer("track-id")) return *id;
  const std::string path = *cl.option("track");
  const TrackUpload upload = client.uploadTrackFile(path, cl.option("name").value_or(""));
  std::cerr << "pitwall: " << (upload.found_stored ? "found stored track " : "uploaded track ")
            << upload.track.at("id") << " for " << path << "\n";
  return upload.track.at("id").get<std::int64_t>();
}

// Writes the identified car (its vehicle document, as `pitwall identify --out-vehicle` does) and
// the job's race line where the flags say; their paths go into `line`.
void fetchOutputs(const CommandLine& cl, ServerClient& client, const nlohmann::json& job,
                  nlohmann::json& line) {
  const nlohmann::json& vehicle_id = job.at("identified_vehicle_id");
  if (auto out_vehicle = cl.option("out-vehicle")) {
    if (!vehicle_id.is_number_integer()) {
      throw RemoteError(kExitNotSolved, "the job names no identified vehicle");
    }
    const nlohmann::json vehicle =
        client.getJson("/v1/vehicles/" + std::to_string(vehicle_id.get<std::int64_t>()));
    writeAtomically(*out_vehicle, vehicle.at("params").dump(2) + "\n");
    line["out_vehicle"] = *out_vehicle;
  }
  if (auto out = cl.option("out")) {
    const std::string format = cl.option("format").value_or("tum");
    const HttpReply reply =
        client.get("/v1/jobs/" + std::to_string(job.at("id").get<std::int64_t>()) +
                   "/raceline?format=" + format);
    writeAtomically(*out, reply.body);
    line["out"] = *out;
    line["format"] = format;
  }
}

}  // namespace

int runIdentifyJobCommand(const std::vector<std::string>& args) {
  const CommandLine cl(
      args,
      {"server", "token", "log", "log-id", "log-name", "track", "track-id", "name", "vehicle",
       "vehicle-id", "model", "out-vehicle", "out", "format", "timeout", "idempotency-key"},
      {"wait", "quiet"});
  if (!cl.positional().empty())
    throw UsageError("unexpected argument '" + cl.positional()[0] + "'");
  if (cl.option("log").has_value() == cl.option("log-id").has_value()) {
    throw UsageError("identify-job needs --log FILE or --log-id N (one of them)");
  }
  if (cl.option("track").has_value() == cl.option("track-id").has_value()) {
    throw UsageError("identify-job needs --track FILE or --track-id N (one of them)");
  }
  if (cl.option("vehicle") && cl.option("vehicle-id")) {
    throw UsageError("give --vehicle FILE or --vehicle-id N, not both");
  }
  if ((cl.option("out") || cl.option("out-vehicle")) && !cl.flag("wait")) {
    throw UsageError("--out and --out-vehicle need --wait (the job must have succeeded)");
  }
  const std::string format = cl.option("format").value_or("tum");
  if (format != "tum" && format != "csv" && format != "json") {
    throw UsageError("--format must be tum, csv or json");
  }
  const std::optional<int> timeout = cl.integer("timeout");
  if (timeout && *timeout <= 0) throw UsageError("--timeout must be positive (s)");
  return remote([&] {
    ServerClient client = connect(cl);
    nlohmann::json options = nlohmann::json::object();
    // The server judges the model's value and names the option it refuses.
    if (auto model = cl.option("model")) options["model"] = *model;
    nlohmann::json request = {{"type", "identify"}, {"options", options}};
    request["log_id"] = logIdFromFlags(cl, client);
    request["track_id"] = trackIdFromFlags(cl, client);
    if (auto path = cl.option("vehicle")) {
      request["vehicle_id"] = client.uploadVehicleFile(*path).at("id");
    } else if (auto id = cl.integer("vehicle-id")) {
      request["vehicle_id"] = *id;
    }
    nlohmann::json job =
        client.postJson("/v1/jobs", request, cl.option("idempotency-key").value_or(""));
    const std::int64_t id = job.at("id").get<std::int64_t>();
    std::cerr << "pitwall: identify job " << id << " " << job.at("state").get<std::string>() << " ("
              << client.baseUrl() << "/v1/jobs/" << id << ")\n";
    if (cl.flag("wait")) {
      job = waitForJob(client, id,
                       timeout ? std::optional(std::chrono::seconds(*timeout)) : std::nullopt,
                       cl.flag("quiet"));
    }
    nlohmann::json line = jobSummary(job);
    line["log_id"] = job.at("log_id");
    line["identified_vehicle_id"] = job.at("identified_vehicle_id");
    const nlohmann::json& result = job.at("result");
    if (result.is_object() && result.contains("identification")) {
      std::cerr << "pitwall: " << identificationTable(result.at("identification"));
      line["identification"] = result.at("identification");
    }
    if (!cl.flag("wait")) {
      std::cout << line.dump() << std::endl;
      return static_cast<int>(kExitOk);
    }
    if (job.at("state") != "succeeded") {
      if (job.at("error").is_string()) {
        std::cerr << "pitwall: identify job " << id << " " << job.at("state").get<std::string>()
                  << ": " << job.at("error").get<std::string>() << "\n";
      }
      std::cout << line.dump() << std::endl;
      return static_cast<int>(kExitNotSolved);
    }
    fetchOutputs(cl, client, job, line);
    std::cout << line.dump() << std::endl;
    return static_cast<int>(kExitOk);
  });
}

}  // namespace pitwall::cli
