// Issue 28 #7: requests racing with one new Idempotency-Key create one job, on PostgreSQL too,
// and the log never shows a key. Before the change (1f7c970) the job was created with a SELECT,
// then an INSERT under READ COMMITTED: eight identical requests gave 202 + 4 x 500 (23505
// duplicate key) + 2 x 200 in one of six batches, and the 500's log line printed the stored key.
#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "tests/integration/server_fixture.hpp"
#include "tests/service/postgres_test_server.hpp"

namespace pitwall::testing {
namespace {

class IdempotencyRaceTest : public ServerTest {
 protected:
  // `batches` rounds of `racers` identical POSTs at once, each round with a new key; every
  // round must create exactly one job that the others replay.
  void race(int batches, int racers) {
    const json fsg = uploadFsg(client());
    const std::string body =
        json{{"type", "lto"}, {"track_id", fsg["id"]}, {"options", {{"nodes", 300}}}}.dump();
    for (int b = 0; b < batches; ++b) {
      const std::string key = "race-key-" + std::to_string(b);
      std::vector<std::optional<httplib::Result>> results(static_cast<std::size_t>(racers));
      std::vector<std::thread> threads;
      for (int i = 0; i < racers; ++i) {
        threads.emplace_back([&, i] {
          auto c = makeClient(port());
          results[static_cast<std::size_t>(i)].emplace(
              c->Post("/v1/jobs", {{"Idempotency-Key", key}}, body, "application/json"));
        });
      }
      for (auto& t : threads) t.join();
      int created = 0, replayed = 0;
      std::set<std::int64_t> ids;
      for (const auto& r : results) {
        ASSERT_TRUE(*r) << "no answer";
        const int status = (*r)->status;
        if (status == 202) ++created;
        if (status == 200) ++replayed;
        EXPECT_TRUE(status == 202 || status == 200) << describe(*r);
        if (status == 202 || status == 200) ids.insert(bodyJson(*r)["id"].get<std::int64_t>());
      }
      EXPECT_EQ(created, 1) << "batch " << b;
      EXPECT_EQ(replayed, racers - 1) << "batch " << b;
      EXPECT_EQ(ids.size(), 1u) << "batch " << b;
    }
    EXPECT_EQ(server().stderrText().find("race-key"), std::string::npos) << server().stderrText();
    expectAliveWithin(150);
  }
};

TEST_F(IdempotencyRaceTest, OneJobPerKeyOnSqlite) {
  start({"--workers", "1"});
  race(6, 8);
}

TEST_F(IdempotencyRaceTest, OneJobPerKeyOnPostgres) {
  if (PostgresTestServer::optedOut()) GTEST_SKIP() << "PITWALL_SKIP_POSTGRES_TESTS=1";
  PostgresTestServer postgres;
  start({"--db", postgres.url(), "--workers", "1"});
  race(6, 8);
}

}  // namespace
}  // namespace pitwall::testing
