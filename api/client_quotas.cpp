#include "api/client_quotas.hpp"

#include "storage/client_usage.hpp"

namespace pitwall::api {

ApiError quotaExceeded(const std::string& quota, std::int64_t limit, const std::string& detail,
                       int retry_after_s) {
  return ApiError(429, "quota_exceeded", "Quota exceeded", detail,
                  nlohmann::json{{"quota", quota}, {"limit", limit}})
      .withHeader("Retry-After", std::to_string(retry_after_s));
}

void checkStoredBytesQuota(storage::Database& db, const ClientQuotas& quotas,
                           const std::string& client, std::size_t adding) {
  const std::int64_t stored = storage::ClientUsage(db).storedBytes(client);
  if (stored + static_cast<std::int64_t>(adding) <= quotas.max_stored_bytes) return;
  throw quotaExceeded(
      "stored_bytes", quotas.max_stored_bytes,
      "this client's uploads hold " + std::to_string(stored) + " bytes; " + std::to_string(adding) +
          " more would pass its quota of " + std::to_string(quotas.max_stored_bytes) +
          " bytes (the server's --max-stored-mb). Identical track uploads are stored once; ask "
          "the server's operator for more",
      3600);
}

}  // namespace pitwall::api
