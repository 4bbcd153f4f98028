// The storage contract: what every engine must do the same (SQLite file and PostgreSQL server).
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "storage/client_usage.hpp"
#include "storage/deployment_store.hpp"
#include "storage/job_store.hpp"
#include "storage/log_store.hpp"
#include "storage/migration_list.hpp"
#include "storage/migrations.hpp"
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
  outcome.state = JobState::Succeeded;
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

// A database at schema version `version`, as a build of that version left it.
std::unique_ptr<Database> databaseAtVersion(StorageContract& test, int version) {
  Database& db = test.db();
  db.execute(db.dialect() == Dialect::Postgres ? "DROP SCHEMA public CASCADE; CREATE SCHEMA public"
                                               : "SELECT 1");
  std::unique_ptr<Database> old = test.connectFresh();
  const auto& steps =
      old->dialect() == Dialect::Postgres ? postgresMigrations() : sqliteMigrations();
  for (int v = 0; v < version; ++v) {
    WriteTransaction tx(*old);
    old->execute(steps[static_cast<std::size_t>(v)]);
    old->setSchemaVersion(v + 1);
    tx.commit();
  }
  return old;
}

TEST_P(StorageContract, AVersion6DatabaseMigratesWithoutLoss) {
  const std::unique_ptr<Database> db = databaseAtVersion(*this, 6);
  db->execute(
      "INSERT INTO tracks (name, format, filename, source, source_sha256, facts, geometry, "
      "created_at) VALUES ('old', 'tum_csv', 'old.csv', 'abcdef', 'h-old', '{\"a\":1}', '[1]', "
      "'2026-01-01T00:00:00.000Z')");
  db->execute(
      "INSERT INTO vehicles (name, params, is_default, created_at) VALUES ('car', '{\"m\":1}', "
      "1, '2026-01-01T00:00:00.000Z')");
  db->execute(
      "INSERT INTO jobs (type, state, track_id, vehicle_id, options, idempotency_key, "
      "request_sha256, max_attempts, created_at) VALUES ('lto', 'queued', 1, 1, '{}', 'k', 'r', "
      "3, '2026-01-01T00:00:00.000Z')");
  db->execute(
      "INSERT INTO regress_runs (suite, solver_version, passed, results, created_at) VALUES "
      "('s', 'v', 1, '[{\"case\":\"a\"}]', '2026-01-01T00:00:00.000Z')");
  migrate(*db);
  EXPECT_EQ(db->schemaVersion(), latestSchemaVersion());
  const auto track = TrackStore(*db).findWithSource(1);
  ASSERT_TRUE(track);
  EXPECT_EQ(track->source, "abcdef");
  EXPECT_EQ(*track->geometry, "[1]");
  EXPECT_EQ(track->stored_bytes, 6 + 7 + 3);  // source, facts and geometry, backfilled
  EXPECT_FALSE(track->content_sha256);
  EXPECT_EQ(track->client, "");
  // Found by its bytes: it has no canonical hash.
  EXPECT_EQ(TrackStore(*db).findByContent("no such hash", "h-old")->id, 1);
  EXPECT_EQ(VehicleStore(*db).find(1)->stored_bytes, 7);
  const auto job = JobStore(*db).find(1);
  ASSERT_TRUE(job);
  EXPECT_EQ(*job->idempotency_key, "k");
  EXPECT_EQ(job->state, JobState::Queued);
  const auto runs = RegressStore(*db).list("s", 10);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].results, "[{\"case\":\"a\"}]");
  EXPECT_EQ(runs[0].stored_bytes, 14);
  // And the migrated database takes new rows as a fresh one does.
  NewJob next;
  next.type = "lto";
  next.track_id = 1;
  next.vehicle_id = 1;
  next.client = "token:x";
  EXPECT_TRUE(JobStore(*db).create(next).second);
}

LogRecord sampleLog(const std::string& source = std::string("time_s,s_m\n0,1\n\0\xfe", 17)) {
  LogRecord l;
  l.name = "lap1";
  l.filename = "lap1.csv";
  l.source = source;
  l.source_sha256 = "h";
  l.facts = "{\"rows\":2}";
  l.client = "token:a";
  return l;
}

TEST_P(StorageContract, LogsKeepTheUploadedBytesAndCountForTheirClient) {
  LogStore logs(db());
  const LogRecord stored = logs.insert(sampleLog());
  EXPECT_TRUE(stored.source.empty());  // find() leaves the bytes in the database
  EXPECT_EQ(stored.facts, "{\"rows\":2}");
  EXPECT_EQ(logs.findWithSource(stored.id)->source, sampleLog().source);
  EXPECT_EQ(stored.stored_bytes, 17 + 10);
  EXPECT_FALSE(logs.find(stored.id + 1));
  logs.insert(sampleLog());
  EXPECT_EQ(logs.list(std::nullopt, 10).size(), 2u);
  EXPECT_EQ(logs.list(stored.id + 1, 10).size(), 1u);
  EXPECT_EQ(ClientUsage(db()).storedBytes("token:a"), 2 * (17 + 10));
}

// The identified car is stored in the transaction that finishes its job, linked to the vehicle
// it came from, its log and the job; a failed, cancelled or late outcome stores none.
TEST_P(StorageContract, AnIdentifiedVehicleIsStoredWithItsJobOrNotAtAll) {
  const SeededJob seeded = seedJob(db(), "identify");
  const std::int64_t log_id = LogStore(db()).insert(sampleLog()).id;
  JobStore jobs(db());
  NewJob job = seeded.job;
  job.log_id = log_id;
  const JobRecord created = jobs.create(job).first;
  EXPECT_EQ(created.log_id, log_id);
  ASSERT_TRUE(jobs.claimNext());
  JobOutcome outcome;
  outcome.state = JobState::Succeeded;
  outcome.result = "{\"status\":\"identified\"}";
  VehicleRecord car;
  car.name = "car (identified from log lap1)";
  car.params = "{\"mass_kg\":200}";
  car.client = "token:a";
  car.parent_vehicle_id = seeded.vehicle_id;
  car.log_id = log_id;
  outcome.new_vehicle = car;
  // A late write of an earlier attempt stores nothing, the vehicle included.
  EXPECT_FALSE(jobs.finish(created.id, 2, outcome));
  EXPECT_EQ(VehicleStore(db()).list(std::nullopt, 10).size(), 1u);
  ASSERT_TRUE(jobs.finish(created.id, 1, outcome));
  const JobRecord done = *jobs.find(created.id);
  ASSERT_TRUE(done.output_vehicle_id);
  const VehicleRecord stored = *VehicleStore(db()).find(*done.output_vehicle_id);
  EXPECT_EQ(stored.name, car.name);
  EXPECT_EQ(stored.params, car.params);
  EXPECT_EQ(stored.parent_vehicle_id, seeded.vehicle_id);
  EXPECT_EQ(stored.log_id, log_id);
  EXPECT_EQ(stored.job_id, created.id);
  EXPECT_FALSE(stored.is_default);
  // An uploaded vehicle has no links.
  const VehicleRecord parent = *VehicleStore(db()).find(seeded.vehicle_id);
  EXPECT_FALSE(parent.job_id);
  EXPECT_FALSE(parent.parent_vehicle_id);

  // A refused identification: failed, no vehicle.
  const JobRecord second = jobs.create(job).first;
  ASSERT_TRUE(jobs.claimNext());
  JobOutcome refused;
  refused.state = JobState::Failed;
  refused.error = "identification refused: the log has 12 usable rows";
  ASSERT_TRUE(jobs.finish(second.id, 1, refused));
  EXPECT_FALSE(jobs.find(second.id)->output_vehicle_id);
  EXPECT_EQ(VehicleStore(db()).list(std::nullopt, 10).size(), 2u);
  EXPECT_EQ(jobs.list(JobFilter{std::nullopt, std::string("identify"), std::nullopt, std::nullopt},
                      std::nullopt, 10)
                .size(),
            2u);
}

TEST_P(StorageContract, AVersion8DatabaseTakesLogsAndIdentifyJobs) {
  const std::unique_ptr<Database> db = databaseAtVersion(*this, 8);
  db->execute(
      "INSERT INTO tracks (name, format, filename, source, source_sha256, facts, created_at) "
      "VALUES ('old', 'tum_csv', 'old.csv', 'abcdef', 'h-old', '{}', '2026-01-01T00:00:00.000Z')");
  db->execute(
      "INSERT INTO vehicles (name, params, is_default, created_at) VALUES ('car', '{}', 1, "
      "'2026-01-01T00:00:00.000Z')");
  db->execute(
      "INSERT INTO jobs (type, state, track_id, vehicle_id, options, max_attempts, created_at, "
      "turn) VALUES ('sweep', 'queued', 1, 1, '{}', 3, '2026-01-01T00:00:00.000Z', 1)");
  migrate(*db);
  EXPECT_EQ(db->schemaVersion(), latestSchemaVersion());
  const JobRecord sweep = *JobStore(*db).find(1);
  EXPECT_EQ(sweep.type, "sweep");
  EXPECT_FALSE(sweep.log_id);
  EXPECT_FALSE(VehicleStore(*db).find(1)->job_id);
  NewJob identify;
  identify.type = "identify";
  identify.track_id = 1;
  identify.vehicle_id = 1;
  identify.log_id = LogStore(*db).insert(sampleLog()).id;
  EXPECT_TRUE(JobStore(*db).create(identify).second);
  // Migrations 9 and 10 each widen the type CHECK (SQLite: by editing the table's stored SQL,
  // which does nothing if its text is not found): after both, every type a build writes is
  // taken (the list the API checks requests against), and the CHECK still refuses others.
  ASSERT_EQ(storedJobTypes().size(), 6u);
  for (const std::string& type : storedJobTypes()) {
    EXPECT_NO_THROW(
        db->execute("INSERT INTO jobs (type, state, track_id, vehicle_id, options, max_attempts, "
                    "created_at, turn) VALUES ('" +
                    type + "', 'queued', 1, 1, '{}', 3, '2026-01-01T00:00:00.000Z', 1)"))
        << type;
  }
  EXPECT_ANY_THROW(db->execute(
      "INSERT INTO jobs (type, state, track_id, vehicle_id, options, max_attempts, created_at, "
      "turn) VALUES ('bogus', 'queued', 1, 1, '{}', 3, '2026-01-01T00:00:00.000Z', 1)"));
}

TEST_P(StorageContract, AnIdenticalTrackIsStoredOnce) {
  TrackStore store(db());
  TrackRecord t = sampleTrack("first", "bytes");
  t.content_sha256 = "canonical-1";
  t.client = "addr:127.0.0.1";
  const auto [stored, created] = store.insertOrFind(t);
  EXPECT_TRUE(created);
  EXPECT_EQ(stored.stored_bytes, 5 + 2);  // "bytes" and "{}"
  TrackRecord again = sampleTrack("second", "bytes\r\n");
  again.content_sha256 = "canonical-1";
  const auto [found, created_again] = store.insertOrFind(again);
  EXPECT_FALSE(created_again);
  EXPECT_EQ(found.id, stored.id);
  EXPECT_EQ(found.name, "first");
  EXPECT_EQ(store.list(std::nullopt, 10).size(), 1u);
  // Rows without a canonical hash never conflict with each other.
  store.insert(sampleTrack("a"));
  store.insert(sampleTrack("b"));
  EXPECT_EQ(store.list(std::nullopt, 10).size(), 3u);
}

TEST_P(StorageContract, ClientUsageCountsUploadsAndQueuedJobs) {
  TrackRecord t = sampleTrack("t", std::string(1000, 'x'));
  t.client = "token:a";
  TrackStore(db()).insert(t);
  VehicleRecord v;
  v.name = "car";
  v.params = std::string(100, 'p');
  v.client = "token:a";
  VehicleStore(db()).insert(v);
  RegressRun run = regressRun("s", "v", true, std::string(50, 'r'));
  run.client = "token:a";
  RegressStore(db()).insert(run);
  ClientUsage usage(db());
  EXPECT_EQ(usage.storedBytes("token:a"), 1000 + 2 + 3 + 100 + 50 + 1 + 1);
  EXPECT_EQ(usage.storedBytes("token:b"), 0);
  EXPECT_EQ(usage.queuedJobs("token:a"), 0);
}

TEST_P(StorageContract, RegressPagesAreBoundedByBytes) {
  RegressStore store(db());
  for (int i = 0; i < 5; ++i) store.insert(regressRun("s", "v", true, std::string(100, 'r')));
  store.insert(regressRun("s", "big", true, std::string(1000, 'b')));
  // 250 bytes a page: the big run is listed without results, then two runs of 102 bytes.
  RegressPage page = store.listPage("s", std::nullopt, 50, 250);
  ASSERT_EQ(page.runs.size(), 3u);
  EXPECT_TRUE(page.runs[0].results_omitted);
  EXPECT_TRUE(page.runs[0].results.empty());
  EXPECT_EQ(page.runs[1].results.size(), 100u);
  EXPECT_TRUE(page.more);
  page = store.listPage("s", page.runs.back().id, 50, 250);
  ASSERT_EQ(page.runs.size(), 2u);
  EXPECT_TRUE(page.more);
  page = store.listPage("s", page.runs.back().id, 50, 250);
  ASSERT_EQ(page.runs.size(), 1u);
  EXPECT_FALSE(page.more);
}

INSTANTIATE_TEST_SUITE_P(Engines, StorageContract,
                         ::testing::Values(Engine::Sqlite, Engine::Postgres),
                         pitwall::testing::engineName);

}  // namespace
}  // namespace pitwall::storage
