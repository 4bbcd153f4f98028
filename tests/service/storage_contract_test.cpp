// The storage contract: what every engine must do the same (SQLite file and PostgreSQL server).
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "storage/deployment_store.hpp"
#include "storage/job_store.hpp"
#include "storage/migration_list.hpp"
#include "storage/regress_store.hpp"
#include "storage/track_store.hpp"
#include "storage/vehicle_store.hpp"
#include "tests/service/sample_records.hpp"
#include "tests/service/storage_engine_fixture.hpp"

namespace pitwall::storage {
namespace {

using pitwall::testing::Engine;
using StorageContract = pitwall::testing::StorageEngineTest;

using pitwall::testing::sampleTrack;

// A queued job of `type` on a fresh track and the default car.
struct SeededJob {
  std::int64_t track_id;
  std::int64_t vehicle_id;
  NewJob job;
};
SeededJob seedJob(Database& db, const std::string& type) {
  SeededJob s{
      TrackStore(db).insert(sampleTrack()).id, VehicleStore(db).ensureDefault("car", "{}"), {}};
  s.job.type = type;
  s.job.track_id = s.track_id;
  s.job.vehicle_id = s.vehicle_id;
  return s;
}

TEST(Migrations, BothEnginesHaveTheSameVersions) {
  EXPECT_EQ(sqliteMigrations().size(), postgresMigrations().size());
  EXPECT_EQ(latestSchemaVersion(), static_cast<int>(postgresMigrations().size()));
}

TEST_P(StorageContract, FreshDatabaseReachesLatestAndReRunIsANoOp) {
  EXPECT_EQ(db().schemaVersion(), latestSchemaVersion());
  migrate(db());
  EXPECT_EQ(db().schemaVersion(), latestSchemaVersion());
}

TEST_P(StorageContract, NewerSchemaIsRefused) {
  {
    WriteTransaction tx(db());
    db().setSchemaVersion(latestSchemaVersion() + 1);
    tx.commit();
  }
  try {
    migrate(db());
    FAIL();
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos);
  }
}

TEST_P(StorageContract, NodesMigratingTogetherTakeTurns) {
  // A second, empty database is what several nodes see on their first start together.
  if (GetParam() == Engine::Postgres) {
    db().execute("DROP SCHEMA public CASCADE; CREATE SCHEMA public");
  } else {
    target_ = dir_.file("fresh.db");
  }
  std::vector<std::thread> nodes;
  std::mutex failures_mutex;
  std::vector<std::string> failures;
  for (int n = 0; n < 3; ++n) {
    nodes.emplace_back([&] {
      try {
        const auto own = connect();
        migrate(*own);
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(failures_mutex);
        failures.emplace_back(e.what());
      }
    });
  }
  for (auto& t : nodes) t.join();
  EXPECT_TRUE(failures.empty()) << failures.size() << " nodes failed, the first: " << failures[0];
  EXPECT_EQ(connect()->schemaVersion(), latestSchemaVersion());
}

TEST_P(StorageContract, WriteTransactionRollsBackWhenNotCommitted) {
  try {
    WriteTransaction tx(db());
    db().execute(
        "INSERT INTO tracks (name, format, filename, source, source_sha256, facts, created_at) "
        "VALUES ('t', 'f', 'x', 'b', 'h', '{}', 'now')");
    throw std::runtime_error("failure between two writes");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(TrackStore(db()).list(std::nullopt, 10).empty());
}

TEST_P(StorageContract, KeepsTheUploadedBytesVerbatim) {
  const TrackRecord t = sampleTrack("binary", std::string("a\0b\r\n\xff\\x00'", 10));
  const TrackRecord stored = TrackStore(db()).insert(t);
  EXPECT_EQ(TrackStore(db()).findWithSource(stored.id)->source, t.source);
  EXPECT_TRUE(TrackStore(db()).find(stored.id)->source.empty());  // existence checks leave it out
  EXPECT_FALSE(TrackStore(db()).find(stored.id + 1));
  EXPECT_FALSE(TrackStore(db()).findWithSource(stored.id + 1));
  EXPECT_EQ(stored.created_at.size(), 24u) << stored.created_at;  // 2026-01-01T00:00:00.000Z
  EXPECT_EQ(stored.created_at.back(), 'Z');
}

TEST_P(StorageContract, TrackListPagesNewestFirst) {
  TrackStore store(db());
  for (int i = 0; i < 5; ++i) store.insert(sampleTrack("t" + std::to_string(i)));
  const auto first = store.list(std::nullopt, 2);
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[0].name, "t4");
  const auto second = store.list(first.back().id, 10);
  ASSERT_EQ(second.size(), 3u);
  EXPECT_EQ(second[0].name, "t2");
  EXPECT_TRUE(second[0].source.empty());  // lists leave the bytes out
}

TEST_P(StorageContract, VehiclesKeepOneDefault) {
  VehicleStore store(db());
  const std::int64_t id = store.ensureDefault("car", "{\"m_kg\":190}");
  EXPECT_EQ(store.ensureDefault("other", "{}"), id);
  VehicleRecord v;
  v.name = "heavy";
  v.params = "{\"m_kg\":250}";
  const VehicleRecord stored = store.insert(v);
  EXPECT_FALSE(stored.is_default);
  EXPECT_TRUE(store.find(id)->is_default);
  EXPECT_EQ(store.find(stored.id)->params, v.params);
  EXPECT_EQ(store.list(std::nullopt, 10).size(), 2u);
  EXPECT_EQ(store.list(stored.id, 10).size(), 1u);
}

TEST_P(StorageContract, ResultFilesAndLapTimesAreStoredWithTheOutcome) {
  const SeededJob seeded = seedJob(db(), "sim");
  JobStore jobs(db());
  const std::int64_t id = jobs.create(seeded.job).first.id;
  ASSERT_TRUE(jobs.claimNext());
  JobOutcome outcome;
  outcome.state = "succeeded";
  const std::string log = std::string("t,x\n0,1\n\0\xfe", 10);
  outcome.files.push_back({"sim_log.csv", "text/csv", log, "d1"});
  outcome.lap_times_s = {20.5, 19.75};
  ASSERT_TRUE(jobs.finish(id, 1, outcome));
  EXPECT_EQ(jobs.file(id, "sim_log.csv")->content, log);
  EXPECT_EQ(jobs.file(id, "sim_log.csv")->content_type, "text/csv");
  EXPECT_FALSE(jobs.file(id, "raceline.csv"));
  const auto laps = jobs.lapTimes(std::nullopt, std::nullopt, 10);
  ASSERT_EQ(laps.size(), 2u);
  EXPECT_EQ(laps[0].lap, 1);
  EXPECT_DOUBLE_EQ(laps[1].lap_time_s, 19.75);
  const auto durations = jobs.finishedDurations("sim");
  ASSERT_EQ(durations.size(), 1u);
  EXPECT_GE(durations[0], 0.0);
  EXPECT_LT(durations[0], 60.0);
}

TEST_P(StorageContract, DeploymentsNewestWins) {
  const SeededJob seeded = seedJob(db(), "lto");
  const std::int64_t track = seeded.track_id;
  const std::int64_t car = seeded.vehicle_id;
  JobStore jobs(db());
  const std::int64_t a = jobs.create(seeded.job).first.id;
  const std::int64_t b = jobs.create(seeded.job).first.id;
  DeploymentStore deployments(db());
  EXPECT_FALSE(deployments.current(track, car));
  deployments.pin(track, car, a, std::string("first"));
  const Deployment second = deployments.pin(track, car, b, std::nullopt);
  EXPECT_EQ(second.job_id, b);
  EXPECT_FALSE(second.note);
  EXPECT_EQ(deployments.current(track, car)->job_id, b);
  const auto history = deployments.history(track, car, 10);
  ASSERT_EQ(history.size(), 2u);
  EXPECT_EQ(*history[1].note, "first");
}

RegressRun regressRun(const std::string& suite, const std::string& version, bool passed,
                      const std::string& results) {
  RegressRun r;
  r.suite = suite;
  r.solver_version = version;
  r.passed = passed;
  r.results = results;
  return r;
}

TEST_P(StorageContract, RegressRunsPerSuiteNewestFirst) {
  RegressStore store(db());
  store.insert(regressRun("nightly", "v1", true, "[]"));
  const RegressRun second = store.insert(regressRun("nightly", "v2", false, "[{}]"));
  store.insert(regressRun("other", "v2", true, "[]"));
  EXPECT_FALSE(second.created_at.empty());
  const auto runs = store.list("nightly", 10);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].solver_version, "v2");
  EXPECT_FALSE(runs[0].passed);
  EXPECT_TRUE(runs[1].passed);
}

INSTANTIATE_TEST_SUITE_P(Engines, StorageContract,
                         ::testing::Values(Engine::Sqlite, Engine::Postgres),
                         pitwall::testing::engineName);

}  // namespace
}  // namespace pitwall::storage
