#pragma once

#include <cstdint>
#include <string>

namespace pitwall::api {

// The event id an SSE client resumes after: the Last-Event-ID header (what a browser's
// EventSource sends on reconnect) or, for clients that cannot set headers, ?last_event_id=.
// Empty means from the start (0). Throws ApiError 400 invalid_header naming the value otherwise.
std::int64_t parseLastEventId(const std::string& text);

}  // namespace pitwall::api
