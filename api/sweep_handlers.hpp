#pragma once

#include "api/api_types.hpp"
#include "api/service_context.hpp"

namespace pitwall::api {

// GET /v1/jobs/{id}/result: the job's result. A sweep's is its table (api/sweep_table.hpp), as
// JSON or, with ?format=csv or Accept: text/csv, as CSV; an LTO or sim job's is its summary.
ApiResponse getJobResult(ServiceContext& ctx, const ApiRequest& request);
// GET /v1/jobs/{id}/points/{point}: one point of a sweep, its whole LTO summary (sensitivities
// of every parameter included).
ApiResponse getSweepPoint(ServiceContext& ctx, const ApiRequest& request);
// GET /v1/jobs/{id}/points/{point}/raceline: that point's race line (the LTO job's JSON form).
ApiResponse getSweepPointRaceLine(ServiceContext& ctx, const ApiRequest& request);

}  // namespace pitwall::api
