#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "clients/cli/server_client.hpp"

namespace pitwall::cli {

// Follows a job's event stream to its final event, drawing a progress bar on stderr when it
// is a terminal and writing one plain line per event otherwise (for logs and CI). Reconnects
// with Last-Event-ID when the connection drops. Returns the job as GET /v1/jobs/{id} gives it
// at the end; throws RemoteError(kExitTimeout) past `timeout`.
nlohmann::json waitForJob(ServerClient& client, std::int64_t job_id,
                          std::optional<std::chrono::seconds> timeout, bool quiet);

// The one-line JSON a script reads: id, type, state, lap time(s), solve time, error.
nlohmann::json jobSummary(const nlohmann::json& job);

}  // namespace pitwall::cli
