#include "api/compare_handlers.hpp"

#include <stdexcept>

#include "api/comparison_json.hpp"
#include "api/pagination.hpp"
#include "api/problem.hpp"
#include "api/resource_json.hpp"
#include "api/result_handlers.hpp"
#include "storage/job_store.hpp"

namespace pitwall::api {

namespace {

ApiError parameterProblem(int status, const std::string& type, const std::string& title,
                          const std::string& parameter, const std::string& detail,
                          nlohmann::json extra = nlohmann::json::object()) {
  extra["parameter"] = parameter;
  return ApiError(status, type, title, detail, std::move(extra));
}

// One side of the comparison: a succeeded LTO job, named by the parameter that chose it.
storage::JobRecord comparableJob(storage::JobStore& jobs, const ApiRequest& request,
                                 const std::string& parameter) {
  const std::optional<std::int64_t> id = queryId(request, parameter);
  if (!id) {
    throw parameterProblem(400, "invalid_parameter", "Invalid query parameter", parameter,
                           parameter + " is required: the id of an LTO job to compare");
  }
  const auto job = jobs.find(*id);
  if (!job) {
    throw parameterProblem(404, "not_found", "Not found", parameter,
                           parameter + ": no job with id " + std::to_string(*id));
  }
  if (job->type != "lto") {
    throw parameterProblem(422, "not_an_lto_job", "Not an LTO job", parameter,
                           parameter + ": job " + std::to_string(job->id) +
                               " is a sim job; compare the LTO jobs whose race lines it drove");
  }
  if (job->state != "succeeded") {
    throw parameterProblem(409, "lto_not_succeeded", "LTO job has no race line", parameter,
                           parameter + ": job " + std::to_string(job->id) + " is " + job->state +
                               "; only succeeded LTO jobs have a race line to compare",
                           nlohmann::json{{"state", job->state}});
  }
  return *job;
}

nlohmann::json describe(const storage::JobRecord& job) {
  const nlohmann::json result = nlohmann::json::parse(job.result.value_or("{}"), nullptr, false);
  nlohmann::json d = {{"job_id", job.id}, {"vehicle_id", job.vehicle_id}};
  for (const char* key : {"scheme", "nodes", "solver_version"}) {
    if (result.is_object() && result.contains(key)) d[key] = result.at(key);
  }
  return d;
}

}  // namespace

ApiResponse compareJobs(ServiceContext& ctx, const ApiRequest& request) {
  ComparisonGrid grid;
  grid.sectors = static_cast<int>(queryInteger(request, "sectors", 3, 100).value_or(10));
  grid.samples = static_cast<int>(queryInteger(request, "samples", 10, 5000).value_or(500));
  storage::JobStore jobs(ctx.db());
  const storage::JobRecord a = comparableJob(jobs, request, "a");
  const storage::JobRecord b = comparableJob(jobs, request, "b");
  if (a.track_id != b.track_id) {
    throw ApiError(
        422, "different_tracks", "Race lines of different tracks",
        "job " + std::to_string(a.id) + " is on track " + std::to_string(a.track_id) + ", job " +
            std::to_string(b.id) + " on track " + std::to_string(b.track_id) +
            "; compare two race lines of one track",
        nlohmann::json{{"parameter", "b"}, {"track_a", a.track_id}, {"track_b", b.track_id}});
  }
  const auto file_a = jobs.file(a.id, kRaceLineJsonFile);
  const auto file_b = jobs.file(b.id, kRaceLineJsonFile);
  if (!file_a || !file_b) {
    throw ApiError(404, "no_result", "No race line",
                   "job " + std::to_string(file_a ? b.id : a.id) + " stored no JSON race line");
  }
  const nlohmann::json stored_a = nlohmann::json::parse(file_a->content, nullptr, false);
  const double length = stored_a.is_object() ? stored_a.value("track_length_m", 0.0) : 0.0;
  try {
    const RaceLineComparison comparison =
        compareRaceLines(lapProfileFromRaceLineJson(file_a->content),
                         lapProfileFromRaceLineJson(file_b->content), length, grid);
    nlohmann::json body = comparisonJson(comparison, describe(a), describe(b));
    body["track_id"] = a.track_id;
    body["sector_count"] = grid.sectors;
    ApiResponse response;
    response.body = dumpJson(body);
    return response;
  } catch (const std::invalid_argument& e) {
    // Stored race lines are the server's own output: one that does not compare is its fault.
    throw ApiError(500, "stored_result_unreadable", "Stored race line unreadable",
                   std::string("comparing jobs ") + std::to_string(a.id) + " and " +
                       std::to_string(b.id) + ": " + e.what());
  }
}

}  // namespace pitwall::api
