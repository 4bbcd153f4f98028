#pragma once

#include "api/api_types.hpp"
#include "api/service_context.hpp"

namespace pitwall::api {

// POST /v1/tracks/{id}/deployment {"job_id", "note"?}: pins a succeeded LTO job of this track
// as the race line its car (the job's vehicle) drives, until pinned again.
ApiResponse pinDeployment(ServiceContext& ctx, const ApiRequest& request);
// GET /v1/tracks/{id}/deployment?vehicle_id=: the current pin and the history.
ApiResponse getDeployment(ServiceContext& ctx, const ApiRequest& request);

}  // namespace pitwall::api
