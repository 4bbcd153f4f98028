#include "storage/log_store.hpp"

#include <string>

namespace pitwall::storage {

namespace {

constexpr const char* kColumns =
    "id, name, filename, source_sha256, facts, client, stored_bytes, created_at";

LogRecord readLog(const Statement& st) {
  LogRecord l;
  l.id = st.columnInt(0);
  l.name = st.columnText(1);
  l.filename = st.columnText(2);
  l.source_sha256 = st.columnText(3);
  l.facts = st.columnText(4);
  l.client = st.columnText(5);
  l.stored_bytes = st.columnInt(6);
  l.created_at = st.columnText(7);
  return l;
}

}  // namespace

LogRecord LogStore::insert(const LogRecord& log) {
  WriteTransaction tx(db_);
  Statement st = db_.prepare(
      std::string("INSERT INTO logs (name, filename, source, source_sha256, facts, client, "
                  "stored_bytes, created_at) VALUES (?, ?, ?, ?, ?, ?, ?, ") +
      db_.nowSql() + ") RETURNING id");
  st.bind(1, log.name).bind(2, log.filename).bindBlob(3, log.source);
  st.bind(4, log.source_sha256).bind(5, log.facts).bind(6, log.client);
  st.bind(7, static_cast<std::int64_t>(log.source.size() + log.facts.size()));
  st.step();
  const std::int64_t id = st.columnInt(0);
  st.run();
  tx.commit();
  return *find(id);
}

std::optional<LogRecord> LogStore::find(std::int64_t id) {
  Statement st = db_.prepare(std::string("SELECT ") + kColumns + " FROM logs WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return readLog(st);
}

std::optional<LogRecord> LogStore::findWithSource(std::int64_t id) {
  Statement st = db_.prepare(std::string("SELECT ") + kColumns + ", source FROM logs WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  LogRecord l = readLog(st);
  l.source = st.columnText(8);
  return l;
}

std::vector<LogRecord> LogStore::list(std::optional<std::int64_t> before_id, int limit) {
  Statement st = db_.prepare(std::string("SELECT ") + kColumns +
                             " FROM logs WHERE (?1 IS NULL OR id < ?1) ORDER BY id DESC LIMIT ?2");
  st.bind(1, before_id).bind(2, limit);
  std::vector<LogRecord> out;
  while (st.step()) out.push_back(readLog(st));
  return out;
}

}  // namespace pitwall::storage
