#pragma once

#include <cstdint>
#include <string>

#include "storage/database.hpp"

namespace pitwall::storage {

// What one client (a quota key, api/client_identity.hpp) holds in the database, for its quotas.
class ClientUsage {
 public:
  explicit ClientUsage(Database& db) : db_(db) {}

  // Bytes of its uploads: tracks (source, facts, geometry), vehicles and regression runs.
  std::int64_t storedBytes(const std::string& client);
  // Its jobs waiting for a worker.
  int queuedJobs(const std::string& client);

 private:
  Database& db_;
};

}  // namespace pitwall::storage
