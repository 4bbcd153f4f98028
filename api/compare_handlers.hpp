#pragma once

#include "api/api_types.hpp"
#include "api/service_context.hpp"

namespace pitwall::api {

// GET /v1/compare?a=JOB&b=JOB[&sectors=K][&samples=M]: two succeeded LTO jobs of one track,
// lap by lap (docs/api.md).
ApiResponse compareJobs(ServiceContext& ctx, const ApiRequest& request);

}  // namespace pitwall::api
