#pragma once

#include <string>
#include <vector>

#include "api/api_types.hpp"
#include "api/service_context.hpp"

namespace pitwall::api {

using Handler = ApiResponse (*)(ServiceContext&, const ApiRequest&);

// One HTTP route: the server registers these and /openapi.json documents them, so the two
// cannot drift apart. `handler` is null for the SSE stream, which the server implements itself.
struct Route {
  const char* method;
  const char* pattern;       // regex with one group per path parameter
  const char* openapi_path;  // e.g. /v1/jobs/{id}
  std::vector<std::string> path_params;
  Handler handler;
  bool write;  // needs a token when tokens are configured
  const char* summary;
  const char* success_status;
  const char* success_type;  // response media type
};

const std::vector<Route>& apiRoutes();
// Routes whose body is a JSON document (jobs, vehicles, deployments, regress runs): they take
// only Content-Type: application/json.
bool takesJsonBody(const Route& route);

ApiResponse health(ServiceContext& ctx, const ApiRequest& request);
ApiResponse metrics(ServiceContext& ctx, const ApiRequest& request);
ApiResponse openapi(ServiceContext& ctx, const ApiRequest& request);

}  // namespace pitwall::api
