#pragma once

#include "api/api_types.hpp"
#include "api/service_context.hpp"

namespace pitwall::api {

// GET /v1/jobs/{id}/analysis?lap=&sectors=&sector_starts=: a lap of a succeeded LTO job or of a
// finished sim job (docs/api.md "Lap analysis").
ApiResponse getJobAnalysis(ServiceContext& ctx, const ApiRequest& request);
// POST /v1/analysis?lto_job_id=&lap=&sectors=&sector_starts=, body: a log in the sim log's CSV
// format (the car's own, converted): the same analysis against that LTO job's race line.
// Nothing is stored.
ApiResponse analyseUploadedLog(ServiceContext& ctx, const ApiRequest& request);

}  // namespace pitwall::api
