#pragma once

#include <memory>
#include <string>
#include <vector>

#include "storage/database.hpp"

struct pg_conn;
struct pg_result;

namespace pitwall::storage {

struct PgResultFree {
  void operator()(pg_result* result) const;
};
using PgResult = std::unique_ptr<pg_result, PgResultFree>;

// One PostgreSQL connection (libpq, RAII). A lost connection is re-opened on the next statement
// outside a transaction; until the server answers, every call throws Failure::Unavailable.
// Write transactions are READ COMMITTED; the stores lock the rows they read before they write
// (lockRowsSql), which is what makes their read-then-write steps safe across nodes.
class PostgresDatabase : public Database {
 public:
  // `url`: a libpq connection URI (postgresql://user:password@host:port/db?...). A statement
  // waits at most `lock_timeout_ms` for a row lock, then fails as Failure::Busy (as SQLite's
  // busy timeout does).
  explicit PostgresDatabase(const std::string& url, int lock_timeout_ms = 10000);
  ~PostgresDatabase() override;

  Dialect dialect() const override { return Dialect::Postgres; }
  void execute(std::string_view sql) override;
  Statement prepare(std::string_view sql) override;
  int changes() const override { return changes_; }
  const std::string& path() const override { return display_; }
  void beginWrite() override;
  void lockSchema() override;
  void lockName(const std::string& name) override;
  int schemaVersion() override;
  void setSchemaVersion(int version) override;
  const char* nowSql() const override;
  const char* epochMsSql() const override;
  const char* lockRowsSql() const override { return " FOR UPDATE"; }
  const char* lockRowsSkipLockedSql() const override { return " FOR UPDATE SKIP LOCKED"; }
  std::string secondsBetweenSql(const std::string& from, const std::string& to) const override;

  // One statement with parameters, all in text format except those flagged binary (bytea).
  // Throws StorageError on failure; on success the rows it changed become changes().
  PgResult run(const std::string& sql, const std::vector<unsigned int>& types,
               const std::vector<const char*>& values, const std::vector<int>& lengths,
               const std::vector<int>& formats);

 private:
  void ensureConnected();
  void readWhatTheServerSentWhileIdle();
  void configureSession();
  PgResult check(PgResult result, const std::string& sql);
  struct ConnFree {
    void operator()(pg_conn* conn) const;
  };
  std::unique_ptr<pg_conn, ConnFree> conn_;
  std::string display_;
  int changes_ = 0;
  bool in_transaction_ = false;
  int lock_timeout_ms_;
};

}  // namespace pitwall::storage
