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

// What an event of the job's stream says, in words: an LTO's "iteration" names its grid ("grid 2
// of at most 5, 1024 nodes: Ipopt iteration 27 (5 on this grid), objective …"), a sim's
// "progress" its lap ("lap 2 of 3, s = 150 m, t = 25.0 s; lap 1: 19.970 s (LTO 19.455 s,
// +2.6%)"). ltoProgressText also reads the local solver's progress in the same shape.
std::string progressText(const std::string& event, const nlohmann::json& data);
std::string ltoProgressText(const nlohmann::json& iteration);
std::string simProgressText(const nlohmann::json& progress);

// The one-line JSON a script reads: id, type, state, lap time(s), solve time, error.
nlohmann::json jobSummary(const nlohmann::json& job);

}  // namespace pitwall::cli
