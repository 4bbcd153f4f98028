#pragma once

#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "storage/database.hpp"
#include "storage/migrations.hpp"
#include "storage/postgres_database.hpp"
#include "storage/sqlite_database.hpp"
#include "tests/service/postgres_test_server.hpp"
#include "tests/service/temp_dir.hpp"

namespace pitwall::testing {

enum class Engine { Sqlite, Postgres };

inline std::string engineName(const ::testing::TestParamInfo<Engine>& info) {
  return info.param == Engine::Sqlite ? "Sqlite" : "Postgres";
}

// One server per test process, started on first use and stopped at exit.
inline PostgresTestServer& sharedPostgres() {
  static PostgresTestServer server;
  return server;
}

// The storage contract: every test of a fixture derived from this runs on both engines, on a
// fresh, migrated database. The PostgreSQL half fails when PostgreSQL is missing unless
// PITWALL_SKIP_POSTGRES_TESTS=1 says to skip it.
class StorageEngineTest : public ::testing::TestWithParam<Engine> {
 public:
  void SetUp() override {
    if (GetParam() == Engine::Postgres) {
      if (PostgresTestServer::optedOut()) GTEST_SKIP() << "PITWALL_SKIP_POSTGRES_TESTS=1";
      target_ = sharedPostgres().url();
      storage::PostgresDatabase admin(target_);
      admin.execute("DROP SCHEMA public CASCADE; CREATE SCHEMA public");
    } else {
      target_ = dir_.file("store.db");
    }
    db_ = connect();
    storage::migrate(*db_);
  }

  // Another connection to the same database, as another thread, process or node would open.
  std::unique_ptr<storage::Database> connect(int lock_timeout_ms = 10000) const {
    if (GetParam() == Engine::Postgres) {
      return std::make_unique<storage::PostgresDatabase>(target_, lock_timeout_ms);
    }
    return std::make_unique<storage::SqliteDatabase>(target_, lock_timeout_ms);
  }

  storage::Database& db() { return *db_; }
  // A connection to an empty database of this engine, not migrated: SQLite, another file;
  // PostgreSQL, this one (the caller empties it first).
  std::unique_ptr<storage::Database> connectFresh() const {
    if (GetParam() == Engine::Postgres) return std::make_unique<storage::PostgresDatabase>(target_);
    return std::make_unique<storage::SqliteDatabase>(dir_.file("fresh.db"));
  }

  TempDir dir_;
  std::string target_;
  std::unique_ptr<storage::Database> db_;
};

}  // namespace pitwall::testing
