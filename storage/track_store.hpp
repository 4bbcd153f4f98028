#pragma once

#include <optional>
#include <vector>

#include "storage/database.hpp"
#include "storage/records.hpp"

namespace pitwall::storage {

class TrackStore {
 public:
  explicit TrackStore(Database& db) : db_(db) {}

  // Stores the record (id and created_at are assigned) and returns it as stored.
  TrackRecord insert(const TrackRecord& track);
  std::optional<TrackRecord> find(std::int64_t id);
  // Newest first, without the source bytes; at most `limit` with id below `before_id` (cursor).
  std::vector<TrackRecord> list(std::optional<std::int64_t> before_id, int limit);

 private:
  Database& db_;
};

}  // namespace pitwall::storage
