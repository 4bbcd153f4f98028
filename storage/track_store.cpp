#include "storage/track_store.hpp"

#include <string>

namespace pitwall::storage {

namespace {

// The columns every read selects; findWithSource adds source and geometry.
constexpr const char* kColumns =
    "id, name, format, filename, source_sha256, facts, created_at, content_sha256, client, "
    "stored_bytes";

TrackRecord readTrack(const Statement& st) {
  TrackRecord t;
  t.id = st.columnInt(0);
  t.name = st.columnText(1);
  t.format = st.columnText(2);
  t.filename = st.columnText(3);
  t.source_sha256 = st.columnText(4);
  t.facts = st.columnText(5);
  t.created_at = st.columnText(6);
  t.content_sha256 = st.columnOptionalText(7);
  t.client = st.columnText(8);
  t.stored_bytes = st.columnInt(9);
  return t;
}

std::string select(const std::string& where) {
  return std::string("SELECT ") + kColumns + " FROM tracks " + where;
}

}  // namespace

std::pair<TrackRecord, bool> TrackStore::insertOrFind(const TrackRecord& track) {
  WriteTransaction tx(db_);
  Statement st = db_.prepare(
      std::string("INSERT INTO tracks (name, format, filename, source, source_sha256, facts, "
                  "geometry, content_sha256, client, stored_bytes, created_at) VALUES (?, ?, ?, "
                  "?, ?, ?, ?, ?, ?, ?, ") +
      db_.nowSql() + ") ON CONFLICT (content_sha256) DO NOTHING RETURNING id");
  const std::int64_t stored_bytes = static_cast<std::int64_t>(
      track.source.size() + track.facts.size() + (track.geometry ? track.geometry->size() : 0));
  st.bind(1, track.name).bind(2, track.format).bind(3, track.filename);
  st.bindBlob(4, track.source).bind(5, track.source_sha256).bind(6, track.facts);
  st.bind(7, track.geometry).bind(8, track.content_sha256).bind(9, track.client);
  st.bind(10, stored_bytes);
  if (!st.step()) {
    // Only a content hash can conflict: an identical upload committed first.
    tx.commit();
    return {*findByContent(track.content_sha256.value_or(""), track.source_sha256), false};
  }
  const std::int64_t id = st.columnInt(0);
  st.run();
  tx.commit();
  return {*find(id), true};
}

std::optional<TrackRecord> TrackStore::find(std::int64_t id) {
  Statement st = db_.prepare(select("WHERE id = ?"));
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return readTrack(st);
}

bool TrackStore::exists(std::int64_t id) {
  Statement st = db_.prepare("SELECT 1 FROM tracks WHERE id = ?");
  st.bind(1, id);
  return st.step();
}

std::optional<TrackRecord> TrackStore::findWithSource(std::int64_t id) {
  Statement st = db_.prepare(std::string("SELECT ") + kColumns +
                             ", source, geometry FROM tracks WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  TrackRecord t = readTrack(st);
  t.source = st.columnText(10);
  t.geometry = st.columnOptionalText(11);
  return t;
}

std::optional<std::string> TrackStore::geometry(std::int64_t id) {
  Statement st = db_.prepare("SELECT geometry FROM tracks WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return st.columnOptionalText(0);
}

std::optional<TrackRecord> TrackStore::findByContent(const std::string& content_sha256,
                                                     const std::string& source_sha256) {
  Statement by_content = db_.prepare(select("WHERE content_sha256 = ?"));
  by_content.bind(1, content_sha256);
  if (by_content.step()) return readTrack(by_content);
  Statement by_bytes =
      db_.prepare(select("WHERE source_sha256 = ? AND content_sha256 IS NULL ORDER BY id LIMIT 1"));
  by_bytes.bind(1, source_sha256);
  if (by_bytes.step()) return readTrack(by_bytes);
  return std::nullopt;
}

void TrackStore::updateSummary(std::int64_t id, std::size_t source_bytes, const std::string& facts,
                               const std::string& geometry) {
  WriteTransaction tx(db_);
  Statement st =
      db_.prepare("UPDATE tracks SET facts = ?, geometry = ?, stored_bytes = ? WHERE id = ?");
  st.bind(1, facts).bind(2, geometry);
  st.bind(3, static_cast<std::int64_t>(source_bytes + facts.size() + geometry.size()));
  st.bind(4, id);
  st.run();
  tx.commit();
}

std::vector<TrackRecord> TrackStore::list(std::optional<std::int64_t> before_id, int limit) {
  Statement st = db_.prepare(select("WHERE (?1 IS NULL OR id < ?1) ORDER BY id DESC LIMIT ?2"));
  st.bind(1, before_id).bind(2, limit);
  std::vector<TrackRecord> out;
  while (st.step()) out.push_back(readTrack(st));
  return out;
}

}  // namespace pitwall::storage
