#pragma once

#include "api/api_types.hpp"
#include "api/service_context.hpp"

namespace pitwall::api {

// POST /v1/regress-runs {suite, solver_version, passed, results: [...]}: what `pitwall regress
// --server` records after a run, so the next night compares with it (--against-db).
ApiResponse createRegressRun(ServiceContext& ctx, const ApiRequest& request);
// GET /v1/regress-runs?suite=&limit=: newest first, with results.
ApiResponse listRegressRuns(ServiceContext& ctx, const ApiRequest& request);

}  // namespace pitwall::api
