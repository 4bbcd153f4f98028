#pragma once

#include <cstddef>

#include "api/api_types.hpp"
#include "api/problem.hpp"
#include "api/service_context.hpp"
#include "solver/analysis/driven_log.hpp"

namespace pitwall::api {

// A stored log holds at most this many rows: 40 minutes of a 40 Hz log, far more than the lap or
// two an identification needs. The bytes are bounded by the server's body limit.
inline constexpr std::size_t kMaxLogRows = 100000;

// POST /v1/logs: a driven run's log in the simulator's CSV format (docs/identify.md), as a
// multipart part "file" or the raw body with ?name=&filename=. Read in full before it is stored:
// 400 unreadable_log names the line and column of the first fault (a missing column, a cell
// that is not a finite number, times that do not increase, too many rows).
ApiResponse createLog(ServiceContext& ctx, const ApiRequest& request);
ApiResponse listLogs(ServiceContext& ctx, const ApiRequest& request);
ApiResponse getLog(ServiceContext& ctx, const ApiRequest& request);

// 400 unreadable_log with the line of the fault when the error knows it.
ApiError unreadableLog(const DrivenLogError& error);

}  // namespace pitwall::api
