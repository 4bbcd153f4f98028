#include "api/sweep_handlers.hpp"

#include "api/decimal_id.hpp"
#include "api/pagination.hpp"
#include "api/problem.hpp"
#include "api/resource_json.hpp"
#include "api/sweep_table.hpp"
#include "storage/job_store.hpp"
#include "storage/sweep_point_store.hpp"

namespace pitwall::api {

namespace {

using nlohmann::json;

bool wantsCsv(const ApiRequest& request) {
  if (auto format = request.queryValue("format")) {
    if (*format == "csv") return true;
    if (*format == "json") return false;
    throw ApiError(400, "invalid_parameter", "Invalid query parameter",
                   "format must be json or csv, got '" + *format + "'",
                   json{{"parameter", "format"}});
  }
  const std::string accept = request.header("accept").value_or("");
  return accept.find("text/csv") != std::string::npos &&
         accept.find("application/json") == std::string::npos;
}

struct SweepPointRef {
  std::int64_t job_id;
  int point;
};

// The sweep and the point of the path: 404 for a job that is not a sweep, or a point past its
// last.
SweepPointRef requirePointOf(ServiceContext& ctx, const ApiRequest& request) {
  const std::int64_t id = pathId(request);
  const auto job = storage::JobStore(ctx.db()).find(id);
  if (!job) throw notFound("job", "no job with id " + std::to_string(id));
  if (!storage::isSweepType(job->type)) {
    throw notFound("point", "job " + std::to_string(id) + " is a " + job->type +
                                " job; points belong to sweep jobs");
  }
  const SweepSpec spec = sweepSpecFromJson(json::parse(job->options));
  const auto it = request.path_params.find("point");
  const std::optional<std::int64_t> point =
      it == request.path_params.end() ? std::nullopt : parseDecimalId(it->second, true);
  if (!point || *point >= spec.points()) {
    throw notFound("point", "sweep " + std::to_string(id) + " has points 0 to " +
                                std::to_string(spec.points() - 1));
  }
  return {id, static_cast<int>(*point)};
}

ApiError pointNotStored(std::int64_t job_id, int point) {
  return ApiError(404, "no_result", "Point not solved yet",
                  "point " + std::to_string(point) + " of sweep " + std::to_string(job_id) +
                      " has not been stored yet (or its solve failed: GET /v1/jobs/" +
                      std::to_string(job_id) + "/result)",
                  json{{"point", point}});
}

}  // namespace

ApiResponse getJobResult(ServiceContext& ctx, const ApiRequest& request) {
  const bool csv = wantsCsv(request);
  storage::JobStore jobs(ctx.db());
  const std::int64_t id = pathId(request);
  const auto job = jobs.find(id);
  if (!job) throw notFound("job", "no job with id " + std::to_string(id));
  ApiResponse response;
  if (!storage::isSweepType(job->type)) {
    if (csv) {
      throw ApiError(
          406, "not_acceptable", "No CSV form",
          "job " + std::to_string(id) + " is a " + job->type +
              " job: its result is JSON only (CSV tables are for sweep and frontier jobs)",
          json{{"parameter", "format"}});
    }
    if (!job->result) {
      throw ApiError(404, "no_result", "No result yet",
                     "job " + std::to_string(id) + " is " + toString(job->state) +
                         "; it has a result once "
                         "it has finished",
                     json{{"state", job->state}});
    }
    // An identify job's result names the vehicle stored with it (the job row holds the link).
    response.body = job->type == "identify" ? dumpJson(jobJson(*job).at("result")) : *job->result;
    return response;
  }
  const SweepSpec spec = sweepSpecFromJson(json::parse(job->options));
  const json table = sweepTableJson(*job, spec, storage::SweepPointStore(ctx.db()).list(job->id));
  if (csv) {
    response.content_type = "text/csv";
    response.body = sweepTableCsv(table);
    response.headers.emplace_back(
        "Content-Disposition",
        "attachment; filename=\"job-" + std::to_string(id) + "-" + job->type + ".csv\"");
  } else {
    response.body = dumpJson(table);
  }
  return response;
}

ApiResponse getSweepPoint(ServiceContext& ctx, const ApiRequest& request) {
  const SweepPointRef ref = requirePointOf(ctx, request);
  const auto stored = storage::SweepPointStore(ctx.db()).find(ref.job_id, ref.point);
  if (!stored) throw pointNotStored(ref.job_id, ref.point);
  json body = json::parse(stored->summary, nullptr, false);
  body["state"] = stored->state;
  body["part_job_id"] = stored->part_job_id;
  ApiResponse response;
  response.body = dumpJson(body);
  return response;
}

ApiResponse getSweepPointRaceLine(ServiceContext& ctx, const ApiRequest& request) {
  const SweepPointRef ref = requirePointOf(ctx, request);
  const auto line = storage::SweepPointStore(ctx.db()).raceLine(ref.job_id, ref.point);
  if (!line) throw pointNotStored(ref.job_id, ref.point);
  ApiResponse response;
  response.body = *line;
  response.headers.emplace_back("Content-Disposition",
                                "attachment; filename=\"job-" + std::to_string(ref.job_id) +
                                    "-point-" + std::to_string(ref.point) + "-raceline.json\"");
  return response;
}

}  // namespace pitwall::api
