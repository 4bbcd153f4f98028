#include "storage/sqlite_database.hpp"

#include <sqlite3.h>

#include <chrono>
#include <utility>

#include "storage/busy_retry.hpp"

namespace pitwall::storage {

namespace {

Failure failureOf(int rc) {
  switch (rc & 0xff) {
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return Failure::Busy;
    case SQLITE_CONSTRAINT:
      return Failure::Constraint;
    default:
      return Failure::Other;
  }
}

[[noreturn]] void fail(sqlite3* db, int rc, const std::string& what) {
  const char* detail = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  throw StorageError(failureOf(rc),
                     "sqlite: " + what + ": " + (detail ? detail : sqlite3_errstr(rc)), rc);
}

class SqliteStatement : public StatementBackend {
 public:
  SqliteStatement(sqlite3* db, std::string_view sql) : db_(db), sql_(sql) {
    const int rc =
        sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &stmt_, nullptr);
    if (rc != SQLITE_OK) fail(db, rc, "prepare '" + sql_ + "'");
  }
  ~SqliteStatement() override { sqlite3_finalize(stmt_); }
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;

  void bindInt(int index, std::int64_t value) override {
    check(sqlite3_bind_int64(stmt_, index, value));
  }
  void bindDouble(int index, double value) override {
    check(sqlite3_bind_double(stmt_, index, value));
  }
  void bindText(int index, std::string_view text) override {
    check(
        sqlite3_bind_text64(stmt_, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8));
  }
  void bindBlob(int index, std::string_view bytes) override {
    check(sqlite3_bind_blob64(stmt_, index, bytes.data(), bytes.size(), SQLITE_TRANSIENT));
  }
  void bindNull(int index, NullOf) override { check(sqlite3_bind_null(stmt_, index)); }

  bool step() override {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail(db_, rc, "step '" + sql_.substr(0, 120) + "'");
  }
  void reset() override {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  bool isNull(int column) const override {
    return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
  }
  std::int64_t columnInt(int column) const override { return sqlite3_column_int64(stmt_, column); }
  double columnDouble(int column) const override { return sqlite3_column_double(stmt_, column); }
  std::string columnText(int column) const override {
    // Blobs and text alike: sqlite3_column_blob then _bytes is the documented safe order.
    const void* data = sqlite3_column_blob(stmt_, column);
    const int size = sqlite3_column_bytes(stmt_, column);
    if (!data || size <= 0) return {};
    return std::string(static_cast<const char*>(data), static_cast<std::size_t>(size));
  }

 private:
  void check(int rc) {
    if (rc != SQLITE_OK) fail(db_, rc, "bind in '" + sql_ + "'");
  }
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
  std::string sql_;
};

}  // namespace

SqliteDatabase::SqliteDatabase(const std::string& path, int busy_timeout_ms) : path_(path) {
  const int rc =
      sqlite3_open_v2(path.c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw StorageError(failureOf(rc), "sqlite: cannot open " + path + ": " + message, rc);
  }
  try {
    sqlite3_extended_result_codes(db_, 1);
    sqlite3_busy_timeout(db_, busy_timeout_ms);
    // Switching a new file to WAL takes an exclusive lock, and SQLite does not wait for it in
    // the busy handler: nodes that opened a fresh database at the same moment got "database is
    // locked" here (8 of 300 runs of StorageContract.NodesMigratingTogetherTakeTurns, and once
    // in CI). So retry it within the connection's busy timeout.
    retryOnBusyUntil([&] { execute("PRAGMA journal_mode=WAL"); },
                     std::chrono::steady_clock::now() + std::chrono::milliseconds(busy_timeout_ms));
    execute("PRAGMA synchronous=NORMAL");
    execute("PRAGMA foreign_keys=ON");
  } catch (...) {
    sqlite3_close_v2(db_);
    throw;
  }
}

SqliteDatabase::~SqliteDatabase() {
  if (db_) sqlite3_close_v2(db_);
}

void SqliteDatabase::execute(std::string_view sql) {
  const std::string text(sql);
  char* error = nullptr;
  const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &error);
  if (rc != SQLITE_OK) {
    const std::string message = error ? error : sqlite3_errstr(rc);
    sqlite3_free(error);
    throw StorageError(failureOf(rc), "sqlite: " + message + " in: " + text.substr(0, 80), rc);
  }
}

Statement SqliteDatabase::prepare(std::string_view sql) {
  return Statement(std::make_unique<SqliteStatement>(db_, sql));
}

int SqliteDatabase::changes() const {
  return sqlite3_changes(db_);
}

void SqliteDatabase::beginWrite() {
  execute("BEGIN IMMEDIATE");
}

int SqliteDatabase::schemaVersion() {
  Statement st = prepare("PRAGMA user_version");
  st.step();
  return static_cast<int>(st.columnInt(0));
}

void SqliteDatabase::setSchemaVersion(int version) {
  execute("PRAGMA user_version=" + std::to_string(version));
}

const char* SqliteDatabase::nowSql() const {
  return "strftime('%Y-%m-%dT%H:%M:%fZ','now')";
}

const char* SqliteDatabase::epochMsSql() const {
  return "CAST((julianday('now') - 2440587.5) * 86400000.0 AS INTEGER)";
}

std::string SqliteDatabase::secondsBetweenSql(const std::string& from,
                                              const std::string& to) const {
  return "(julianday(" + to + ") - julianday(" + from + ")) * 86400.0";
}

}  // namespace pitwall::storage
