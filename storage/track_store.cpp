#include "storage/track_store.hpp"

#include <string>

namespace pitwall::storage {

namespace {

TrackRecord readTrack(const Statement& st, bool with_source) {
  TrackRecord t;
  t.id = st.columnInt(0);
  t.name = st.columnText(1);
  t.format = st.columnText(2);
  t.filename = st.columnText(3);
  t.source_sha256 = st.columnText(4);
  t.facts = st.columnText(5);
  t.created_at = st.columnText(6);
  if (with_source) {
    t.source = st.columnText(7);
    t.geometry = st.columnOptionalText(8);
  }
  return t;
}

}  // namespace

TrackRecord TrackStore::insert(const TrackRecord& track) {
  WriteTransaction tx(db_);
  Statement st = db_.prepare(
      std::string("INSERT INTO tracks (name, format, filename, source, source_sha256, facts, "
                  "geometry, created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ") +
      db_.nowSql() + ") RETURNING id");
  st.bind(1, track.name).bind(2, track.format).bind(3, track.filename);
  st.bindBlob(4, track.source).bind(5, track.source_sha256).bind(6, track.facts);
  st.bind(7, track.geometry);
  st.step();
  const std::int64_t id = st.columnInt(0);
  st.run();
  tx.commit();
  return *find(id);
}

std::optional<TrackRecord> TrackStore::find(std::int64_t id) {
  Statement st = db_.prepare(
      "SELECT id, name, format, filename, source_sha256, facts, created_at, source, geometry "
      "FROM tracks WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return readTrack(st, true);
}

std::vector<TrackRecord> TrackStore::list(std::optional<std::int64_t> before_id, int limit) {
  Statement st = db_.prepare(
      "SELECT id, name, format, filename, source_sha256, facts, created_at FROM tracks "
      "WHERE (?1 IS NULL OR id < ?1) ORDER BY id DESC LIMIT ?2");
  st.bind(1, before_id).bind(2, limit);
  std::vector<TrackRecord> out;
  while (st.step()) out.push_back(readTrack(st, false));
  return out;
}

}  // namespace pitwall::storage
