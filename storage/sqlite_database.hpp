#pragma once

#include <string>

#include "storage/database.hpp"

struct sqlite3;

namespace pitwall::storage {

// One SQLite connection (RAII). SQLite serialises writers: a write transaction is
// BEGIN IMMEDIATE, which takes the file's write lock at once.
class SqliteDatabase : public Database {
 public:
  // Opens (creating if needed) and sets WAL, synchronous=NORMAL, foreign_keys and busy_timeout.
  // WAL + NORMAL survives a process crash (kill -9) with every committed transaction.
  explicit SqliteDatabase(const std::string& path, int busy_timeout_ms = 10000);
  ~SqliteDatabase() override;

  Dialect dialect() const override { return Dialect::Sqlite; }
  void execute(std::string_view sql) override;
  Statement prepare(std::string_view sql) override;
  int changes() const override;
  const std::string& path() const override { return path_; }
  void beginWrite() override;
  void lockSchema() override {}  // BEGIN IMMEDIATE already excludes every other writer
  void lockName(const std::string&) override {}  // so does it for any name
  int schemaVersion() override;
  void setSchemaVersion(int version) override;
  const char* nowSql() const override;
  const char* epochMsSql() const override;
  const char* lockRowsSql() const override { return ""; }
  const char* lockRowsSkipLockedSql() const override { return ""; }
  std::string secondsBetweenSql(const std::string& from, const std::string& to) const override;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

}  // namespace pitwall::storage
