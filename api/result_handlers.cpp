#include "api/result_handlers.hpp"

#include "api/pagination.hpp"
#include "api/problem.hpp"
#include "storage/deployment_store.hpp"
#include "storage/job_store.hpp"
#include "storage/track_store.hpp"

namespace pitwall::api {

namespace {

const char* raceLineFile(const ApiRequest& request) {
  if (auto format = request.queryValue("format")) {
    if (*format == "tum") return kRaceLineTumFile;
    if (*format == "csv") return kRaceLineCsvFile;
    if (*format == "json") return kRaceLineJsonFile;
    throw ApiError(400, "invalid_parameter", "Invalid query parameter",
                   "format must be tum, csv or json, got '" + *format + "'",
                   nlohmann::json{{"parameter", "format"}});
  }
  const std::string accept = request.header("accept").value_or("");
  if (accept.find("application/json") != std::string::npos) return kRaceLineJsonFile;
  if (accept.find("text/csv") != std::string::npos) return kRaceLineCsvFile;
  return kRaceLineTumFile;  // what the car and TUM tools read
}

ApiResponse fileResponse(const ApiRequest& request, const storage::JobFile& file,
                         const storage::JobRecord& job) {
  ApiResponse response;
  const std::string etag = "\"" + file.sha256 + "\"";
  response.headers.emplace_back("ETag", etag);
  response.headers.emplace_back("X-Pitwall-Job-Id", std::to_string(job.id));
  response.headers.emplace_back("X-Content-SHA256", file.sha256);
  response.headers.emplace_back("Cache-Control", "no-cache");
  const nlohmann::json result =
      nlohmann::json::parse(job.result.value_or("{}"), nullptr, false, true);
  if (result.is_object() && result.contains("solver_version")) {
    response.headers.emplace_back("X-Pitwall-Solver-Version",
                                  result.at("solver_version").get<std::string>());
  }
  if (auto match = request.header("if-none-match")) {
    if (*match == etag || *match == "*" || *match == "W/" + etag) {
      response.status = 304;
      response.content_type.clear();
      return response;
    }
  }
  response.content_type = file.content_type;
  response.body = file.content;
  // A name that says what the file is, for browsers and `curl -OJ`.
  const std::string extension = file.content_type == "application/json" ? ".json" : ".csv";
  std::string stem = file.name.substr(0, file.name.find('.'));
  if (file.name == kRaceLineTumFile) stem = "raceline_tum";
  response.headers.emplace_back(
      "Content-Disposition",
      "attachment; filename=\"job-" + std::to_string(job.id) + "-" + stem + extension + "\"");
  return response;
}

storage::JobRecord requireJob(storage::JobStore& jobs, std::int64_t id) {
  const auto job = jobs.find(id);
  if (!job) throw notFound("job", "no job with id " + std::to_string(id));
  return *job;
}

}  // namespace

ApiResponse getJobRaceLine(ServiceContext& ctx, const ApiRequest& request) {
  const char* name = raceLineFile(request);
  storage::JobStore jobs(ctx.db());
  const storage::JobRecord job = requireJob(jobs, pathId(request));
  if (job.type != "lto" && job.type != "identify") {
    throw notFound("race line", "job " + std::to_string(job.id) + " is a " + job.type +
                                    " job; race lines are for LTO and identify jobs" +
                                    (job.lto_job_id ? "; it follows that of LTO job " +
                                                          std::to_string(*job.lto_job_id)
                                                    : std::string()));
  }
  const auto file = jobs.file(job.id, name);
  if (!file) {
    throw ApiError(
        404, "no_result", "No race line",
        "job " + std::to_string(job.id) + " is " + toString(job.state) +
            (job.state == storage::JobState::Failed ? ": " + job.error.value_or("") : "") +
            "; a race line exists once it has succeeded",
        nlohmann::json{{"state", job.state}});
  }
  return fileResponse(request, *file, job);
}

ApiResponse getTrackRaceLine(ServiceContext& ctx, const ApiRequest& request) {
  const char* name = raceLineFile(request);
  const std::int64_t track_id = pathId(request);
  storage::Database& db = ctx.db();
  if (!storage::TrackStore(db).exists(track_id)) {
    throw notFound("track", "no track with id " + std::to_string(track_id));
  }
  const std::int64_t vehicle_id = queryId(request, "vehicle_id").value_or(ctx.defaultVehicleId());
  storage::JobStore jobs(db);
  // The pinned race line when there is one: the car drives what was deployed, not whatever
  // finished last.
  const auto pinned = storage::DeploymentStore(db).current(track_id, vehicle_id);
  const auto job =
      pinned ? jobs.find(pinned->job_id) : jobs.latestSucceededLto(track_id, vehicle_id);
  if (!job) {
    throw ApiError(404, "no_result", "No race line",
                   "no succeeded LTO job for track " + std::to_string(track_id) + " and vehicle " +
                       std::to_string(vehicle_id) + "; POST /v1/jobs first");
  }
  const auto file = jobs.file(job->id, name);
  if (!file) throw notFound("race line", "job " + std::to_string(job->id) + " stored no race line");
  ApiResponse response = fileResponse(request, *file, *job);
  response.headers.emplace_back("X-Pitwall-Deployed", pinned ? "true" : "false");
  return response;
}

namespace {

// "an LTO job", "a sim job": a job type as the errors say it.
std::string jobKind(const std::string& type) {
  if (type == "lto") return "an LTO job";
  if (type == "identify") return "an identify job";
  return "a " + type + " job";
}

// A CSV a finished job of `type` stored under `name`; `what` names it in the errors, `plural`
// too ("logs are for sim jobs").
ApiResponse storedJobFile(ServiceContext& ctx, const ApiRequest& request, const char* type,
                          const char* name, const std::string& what, const std::string& plural) {
  storage::JobStore jobs(ctx.db());
  const storage::JobRecord job = requireJob(jobs, pathId(request));
  if (job.type != type) {
    throw notFound(what, "job " + std::to_string(job.id) + " is " + jobKind(job.type) + "; " +
                             plural + " are for " + type + " jobs");
  }
  const auto file = jobs.file(job.id, name);
  if (!file) {
    throw ApiError(
        404, "no_result", "No " + what,
        "job " + std::to_string(job.id) + " is " + toString(job.state) +
            (job.state == storage::JobState::Failed ? ": " + job.error.value_or("") : "") +
            "; no " + what + " stored",
        nlohmann::json{{"state", job.state}});
  }
  return fileResponse(request, *file, job);
}

}  // namespace

ApiResponse getSimLog(ServiceContext& ctx, const ApiRequest& request) {
  return storedJobFile(ctx, request, "sim", kSimLogFile, "log", "logs");
}

ApiResponse getIdentifyResiduals(ServiceContext& ctx, const ApiRequest& request) {
  return storedJobFile(ctx, request, "identify", kIdentifyResidualsFile, "residuals", "residuals");
}

}  // namespace pitwall::api
