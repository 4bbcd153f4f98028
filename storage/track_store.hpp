#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "storage/database.hpp"
#include "storage/records.hpp"

namespace pitwall::storage {

// Tracks as uploaded. Every read but findWithSource() leaves the source bytes (up to the body
// limit, 16 MB) in the database: an existence check or the facts need a few hundred bytes.
class TrackStore {
 public:
  explicit TrackStore(Database& db) : db_(db) {}

  // Stores the record (id and created_at are assigned) and returns it as stored (without its
  // source), or, when a track with the same content_sha256 is stored already (an identical
  // upload racing this one), that track and false.
  std::pair<TrackRecord, bool> insertOrFind(const TrackRecord& track);
  TrackRecord insert(const TrackRecord& track) { return insertOrFind(track).first; }
  // Without source and geometry.
  std::optional<TrackRecord> find(std::int64_t id);
  bool exists(std::int64_t id);
  // Everything, the uploaded bytes included: for the worker that solves on the track.
  std::optional<TrackRecord> findWithSource(std::int64_t id);
  // The stored drawing; nullopt when the track is unknown or was stored before geometry was.
  std::optional<std::string> geometry(std::int64_t id);
  // The track an identical upload finds: the same canonical hash, or, for tracks stored before
  // the canonical hash existed, the same bytes.
  std::optional<TrackRecord> findByContent(const std::string& content_sha256,
                                           const std::string& source_sha256);
  // Facts and geometry recomputed for a track stored before they were complete.
  void updateSummary(std::int64_t id, std::size_t source_bytes, const std::string& facts,
                     const std::string& geometry);
  // Newest first, without the source bytes; at most `limit` with id below `before_id` (cursor).
  std::vector<TrackRecord> list(std::optional<std::int64_t> before_id, int limit);

 private:
  Database& db_;
};

}  // namespace pitwall::storage
