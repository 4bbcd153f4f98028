#pragma once

#include <optional>
#include <vector>

#include "storage/database.hpp"
#include "storage/records.hpp"

namespace pitwall::storage {

// Logs as uploaded. Reads other than findWithSource() leave the bytes in the database.
class LogStore {
 public:
  explicit LogStore(Database& db) : db_(db) {}

  // Stores the record (id and created_at are assigned) and returns it as stored, without source.
  LogRecord insert(const LogRecord& log);
  std::optional<LogRecord> find(std::int64_t id);
  std::optional<LogRecord> findWithSource(std::int64_t id);
  // Newest first, without the bytes; at most `limit` with id below `before_id` (cursor).
  std::vector<LogRecord> list(std::optional<std::int64_t> before_id, int limit);

 private:
  Database& db_;
};

}  // namespace pitwall::storage
