#pragma once

#include "api/api_types.hpp"
#include "api/service_context.hpp"

namespace pitwall::api {

// POST /v1/jobs {type, track_id, vehicle_id?, lto_job_id? (sim), options?}; Idempotency-Key.
ApiResponse createJob(ServiceContext& ctx, const ApiRequest& request);
// GET /v1/jobs?state=&type=&track_id=&vehicle_id=&limit=&cursor=
ApiResponse listJobs(ServiceContext& ctx, const ApiRequest& request);
ApiResponse getJob(ServiceContext& ctx, const ApiRequest& request);
ApiResponse cancelJob(ServiceContext& ctx, const ApiRequest& request);
// GET /v1/job-options: every job option's default, as a job without "options" stores them.
ApiResponse jobOptionDefaults(ServiceContext& ctx, const ApiRequest& request);
// GET /v1/lap-times?track_id=&vehicle_id=&limit=
ApiResponse listLapTimes(ServiceContext& ctx, const ApiRequest& request);

}  // namespace pitwall::api
