// What only the PostgreSQL engine has: placeholders, a server that goes away and comes back.
#include <cstdlib>

#include <gtest/gtest.h>

#include "storage/migrations.hpp"
#include "storage/open_database.hpp"
#include "storage/postgres_database.hpp"
#include "storage/postgres_placeholders.hpp"
#include "storage/track_store.hpp"
#include "tests/service/postgres_test_server.hpp"
#include "tests/service/sample_records.hpp"

namespace pitwall::storage {
namespace {

using pitwall::testing::PostgresTestServer;

TEST(PostgresPlaceholders, NumbersBareOnesAndKeepsNumberedOnes) {
  EXPECT_EQ(toPostgresPlaceholders("a = ? AND b = ?"), "a = $1 AND b = $2");
  EXPECT_EQ(toPostgresPlaceholders("(?1 IS NULL OR x = ?1) LIMIT ?12"),
            "($1 IS NULL OR x = $1) LIMIT $12");
  EXPECT_EQ(toPostgresPlaceholders("x = '?' AND \"odd?\" = ? AND y = 'it''s ?'"),
            "x = '?' AND \"odd?\" = $1 AND y = 'it''s ?'");
}

TEST(PostgresUrl, SelectsTheEngineAndHidesThePassword) {
  EXPECT_TRUE(isPostgresUrl("postgresql://u@h/db"));
  EXPECT_TRUE(isPostgresUrl("postgres://u@h/db"));
  EXPECT_FALSE(isPostgresUrl("/var/lib/pitwall/pitwall.sqlite3"));
  EXPECT_FALSE(isPostgresUrl("postgresql.db"));
  EXPECT_EQ(withoutPassword("postgresql://pit:s3cret@db:5432/pitwall"),
            "postgresql://pit:***@db:5432/pitwall");
  EXPECT_EQ(withoutPassword("postgresql://pit@db/pitwall"), "postgresql://pit@db/pitwall");
  EXPECT_EQ(withoutPassword("postgresql://pit@/db?host=/run&password=s3cret&port=5"),
            "postgresql://pit@/db?host=/run&password=***&port=5");
  EXPECT_EQ(withoutPassword("postgresql:///db?password=s3cret"), "postgresql:///db?password=***");
}

TEST(PostgresErrors, AConstraintErrorDoesNotQuoteTheRowsValues) {
  if (PostgresTestServer::optedOut()) GTEST_SKIP() << "PITWALL_SKIP_POSTGRES_TESTS=1";
  PostgresTestServer server;
  PostgresDatabase db(server.url());
  db.execute("CREATE TABLE keyed (k TEXT UNIQUE)");
  // As the stores write: values bound, never in the SQL text the message names.
  const auto insert = [&] {
    Statement st = db.prepare("INSERT INTO keyed VALUES (?)");
    st.bind(1, "sha256-of-a-token:idem-s3cret");
    st.run();
  };
  insert();
  try {
    insert();
    FAIL() << "no unique violation";
  } catch (const StorageError& e) {
    EXPECT_TRUE(e.isConstraint());
    const std::string what = e.what();
    EXPECT_NE(what.find("duplicate key"), std::string::npos) << what;
    EXPECT_NE(what.find("23505"), std::string::npos) << what;
    EXPECT_EQ(what.find("s3cret"), std::string::npos) << what;
  }
}

TEST(PostgresTestServer, MissingBinariesFailLoudly) {
  ::setenv("PITWALL_PG_BIN", "/nonexistent/postgresql/bin", 1);
  try {
    PostgresTestServer server;
    ::unsetenv("PITWALL_PG_BIN");
    FAIL() << "started without binaries";
  } catch (const std::runtime_error& e) {
    ::unsetenv("PITWALL_PG_BIN");
    EXPECT_NE(std::string(e.what()).find("not installed"), std::string::npos) << e.what();
  }
}

class PostgresServerGoesAway : public ::testing::Test {
 protected:
  void SetUp() override {
    if (PostgresTestServer::optedOut()) GTEST_SKIP() << "PITWALL_SKIP_POSTGRES_TESTS=1";
    server_ = std::make_unique<PostgresTestServer>();
  }
  std::unique_ptr<PostgresTestServer> server_;
};

TEST_F(PostgresServerGoesAway, UnreachableIsUnavailableThenTheConnectionComesBack) {
  PostgresDatabase db(server_->url());
  migrate(db);
  TrackStore(db).insert(pitwall::testing::sampleTrack());
  server_->stop();
  try {
    TrackStore(db).list(std::nullopt, 10);
    FAIL() << "a stopped server answered";
  } catch (const StorageError& e) {
    EXPECT_TRUE(e.isUnavailable()) << e.what();
  }
  try {
    PostgresDatabase fresh(server_->url());
    FAIL() << "connected to a stopped server";
  } catch (const StorageError& e) {
    EXPECT_TRUE(e.isUnavailable()) << e.what();
  }
  server_->start();
  // The same connection object reconnects on its next statement.
  EXPECT_EQ(TrackStore(db).list(std::nullopt, 10).size(), 1u);
}

TEST_F(PostgresServerGoesAway, AnIdleConnectionOutlivesARestartItDidNotSee) {
  PostgresDatabase db(server_->url());
  migrate(db);
  TrackStore(db).insert(pitwall::testing::sampleTrack());
  server_->stop();
  server_->start();
  // The old session ended while nothing was asked of it: the next statement runs on a new one
  // instead of failing on the server's goodbye.
  EXPECT_EQ(TrackStore(db).list(std::nullopt, 10).size(), 1u);
  TrackStore(db).insert(pitwall::testing::sampleTrack("u", "another source"));
  EXPECT_EQ(TrackStore(db).list(std::nullopt, 10).size(), 2u);
}

TEST_F(PostgresServerGoesAway, ALostTransactionWritesNothingAfterTheBreak) {
  PostgresDatabase db(server_->url());
  migrate(db);
  try {
    WriteTransaction tx(db);
    TrackStore(db).list(std::nullopt, 1);
    server_->stop();
    server_->start();
    // The transaction died with the old connection: this insert must not run on a new one.
    db.execute(
        "INSERT INTO tracks (name, format, filename, source, source_sha256, facts, created_at) "
        "VALUES ('t', 'f', 'x', 'b', 'h', '{}', 'now')");
    tx.commit();
    FAIL() << "wrote after the connection broke";
  } catch (const StorageError& e) {
    EXPECT_TRUE(e.isUnavailable()) << e.what();
  }
  EXPECT_TRUE(TrackStore(db).list(std::nullopt, 10).empty());
}

}  // namespace
}  // namespace pitwall::storage
