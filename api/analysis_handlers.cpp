#include "api/analysis_handlers.hpp"

#include "api/job_laps.hpp"
#include "api/lap_analysis_json.hpp"
#include "api/lap_context.hpp"
#include "api/pagination.hpp"
#include "api/problem.hpp"
#include "api/resource_json.hpp"

namespace pitwall::api {

namespace {

ApiResponse analysisResponse(ServiceContext& ctx, const ApiRequest& request, const JobLaps& laps) {
  const std::size_t lap = chosenLap(laps, queryInteger(request, "lap", 1, 1000), "lap", false);
  const VehicleParams vehicle = storedVehicle(ctx, laps.vehicle_id);
  const SectorChoice sectors = requestedSectors(ctx, request, laps, vehicle);
  ApiResponse response;
  response.body = dumpJson(lapAnalysisJson(laps, lap, sectors, vehicle));
  return response;
}

}  // namespace

ApiResponse getJobAnalysis(ServiceContext& ctx, const ApiRequest& request) {
  storage::JobStore jobs(ctx.db());
  return analysisResponse(ctx, request, lapsOfJob(jobs, pathId(request), "id"));
}

ApiResponse analyseUploadedLog(ServiceContext& ctx, const ApiRequest& request) {
  const std::optional<std::int64_t> lto = queryId(request, "lto_job_id");
  if (!lto) {
    throw ApiError(400, "invalid_parameter", "Invalid query parameter",
                   "lto_job_id is required: the LTO job whose race line the log drove",
                   nlohmann::json{{"parameter", "lto_job_id"}});
  }
  if (request.body.empty()) {
    throw badRequest("empty_upload", "the body is empty: send the log as text/csv");
  }
  storage::JobStore jobs(ctx.db());
  return analysisResponse(ctx, request, lapsOfLog(jobs, request.body, *lto));
}

}  // namespace pitwall::api
