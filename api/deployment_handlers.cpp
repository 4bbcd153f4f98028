#include "api/deployment_handlers.hpp"

#include "api/json_body.hpp"
#include "api/pagination.hpp"
#include "api/problem.hpp"
#include "api/resource_json.hpp"
#include "storage/deployment_store.hpp"
#include "storage/job_store.hpp"
#include "storage/track_store.hpp"

namespace pitwall::api {

namespace {

nlohmann::json deploymentJson(const storage::Deployment& d) {
  return {{"id", d.id},
          {"track_id", d.track_id},
          {"vehicle_id", d.vehicle_id},
          {"job_id", d.job_id},
          {"note", d.note ? nlohmann::json(*d.note) : nlohmann::json(nullptr)},
          {"pinned_at", d.pinned_at}};
}

std::int64_t requireTrack(ServiceContext& ctx, const ApiRequest& request) {
  const std::int64_t id = pathId(request);
  if (!storage::TrackStore(ctx.db()).exists(id)) {
    throw notFound("track", "no track with id " + std::to_string(id));
  }
  return id;
}

}  // namespace

ApiResponse pinDeployment(ServiceContext& ctx, const ApiRequest& request) {
  const std::int64_t track_id = requireTrack(ctx, request);
  const nlohmann::json body = parseJsonObject(request.body);
  FieldReader in(body, "");
  const std::optional<std::int64_t> job_id = in.integer("job_id", 1, INT64_MAX);
  const std::optional<std::string> note = in.string("note", 500);
  in.rejectUnknown();
  if (!job_id) throw invalidField("job_id", "required: the LTO job whose race line to deploy");
  const auto job = storage::JobStore(ctx.db()).find(*job_id);
  if (!job || job->type != "lto") {
    throw ApiError(422, "unknown_reference", "Unknown reference",
                   "job_id: no LTO job " + std::to_string(*job_id),
                   nlohmann::json{{"field", "job_id"}});
  }
  if (job->track_id != track_id) {
    throw invalidField("job_id", "job " + std::to_string(job->id) + " solved track " +
                                     std::to_string(job->track_id) + ", not track " +
                                     std::to_string(track_id));
  }
  if (job->state != storage::JobState::Succeeded) {
    throw ApiError(409, "lto_not_succeeded", "LTO job has no race line",
                   "job_id: job " + std::to_string(job->id) + " is " + toString(job->state),
                   nlohmann::json{{"field", "job_id"}, {"state", job->state}});
  }
  const storage::Deployment d =
      storage::DeploymentStore(ctx.db()).pin(track_id, job->vehicle_id, job->id, note);
  return createdResponse(deploymentJson(d),
                         "/v1/tracks/" + std::to_string(track_id) +
                             "/deployment?vehicle_id=" + std::to_string(job->vehicle_id));
}

ApiResponse getDeployment(ServiceContext& ctx, const ApiRequest& request) {
  const std::int64_t track_id = requireTrack(ctx, request);
  const std::int64_t vehicle_id = queryId(request, "vehicle_id").value_or(ctx.defaultVehicleId());
  const auto history = storage::DeploymentStore(ctx.db()).history(track_id, vehicle_id, 100);
  nlohmann::json items = nlohmann::json::array();
  for (const auto& d : history) items.push_back(deploymentJson(d));
  ApiResponse response;
  response.body = dumpJson({{"track_id", track_id},
                            {"vehicle_id", vehicle_id},
                            {"current", history.empty() ? nlohmann::json(nullptr) : items[0]},
                            {"history", items}});
  return response;
}

}  // namespace pitwall::api
