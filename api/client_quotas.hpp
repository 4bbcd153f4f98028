#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "api/problem.hpp"
#include "storage/database.hpp"

namespace pitwall::api {

// What one client (api/client_identity.hpp) may hold at once; 429 quota_exceeded with
// Retry-After beyond. Queued jobs and open streams free up by themselves; stored bytes do not
// (uploads are kept), so that answer says who can raise the limit.
struct ClientQuotas {
  int max_queued_jobs = 100;                     // --max-queued-jobs
  std::int64_t max_stored_bytes = 1024LL << 20;  // --max-stored-mb
  int max_streams = 8;                           // --max-client-streams
};

// 429 quota_exceeded: `quota` names which ("queued_jobs", "stored_bytes", "event_streams"),
// `limit` its value.
ApiError quotaExceeded(const std::string& quota, std::int64_t limit, const std::string& detail,
                       int retry_after_s);

// Before an upload of `adding` bytes is parsed or stored: 429 when the client's stored uploads
// would pass max_stored_bytes. Uploads in flight at once may pass the check together; each is
// at most the body limit.
void checkStoredBytesQuota(storage::Database& db, const ClientQuotas& quotas,
                           const std::string& client, std::size_t adding);

}  // namespace pitwall::api
