#include <atomic>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "storage/job_store.hpp"
#include "storage/migrations.hpp"
#include "storage/progress_writer.hpp"
#include "storage/track_store.hpp"
#include "storage/vehicle_store.hpp"
#include "tests/service/temp_dir.hpp"

namespace pitwall::storage {
namespace {

using pitwall::testing::TempDir;

class JobStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    migrate(db_);
    TrackRecord t;
    t.name = "t";
    t.format = "f";
    t.filename = "x";
    t.source = "s";
    t.source_sha256 = "h";
    t.facts = "{}";
    track_id_ = TrackStore(db_).insert(t).id;
    vehicle_id_ = VehicleStore(db_).ensureDefault("car", "{}");
  }
  NewJob newJob(const std::string& key = "") {
    NewJob j;
    j.type = "lto";
    j.track_id = track_id_;
    j.vehicle_id = vehicle_id_;
    j.max_attempts = 2;
    if (!key.empty()) j.idempotency_key = key;
    j.request_sha256 = "r1";
    return j;
  }
  std::vector<std::string> eventKinds(std::int64_t id) {
    std::vector<std::string> kinds;
    std::int64_t expected = 1;
    for (const JobEvent& e : jobs_.eventsAfter(id, 0, 1000)) {
      EXPECT_EQ(e.seq, expected++) << "event ids have a gap";
      kinds.push_back(e.kind);
    }
    return kinds;
  }

  TempDir dir_;
  Database db_{dir_.file("jobs.db")};
  JobStore jobs_{db_};
  std::int64_t track_id_ = 0;
  std::int64_t vehicle_id_ = 0;
};

TEST_F(JobStoreTest, LifecycleWritesStateAndEventsTogether) {
  const auto [job, created] = jobs_.create(newJob());
  EXPECT_TRUE(created);
  EXPECT_EQ(job.state, "queued");
  const auto claimed = jobs_.claimNext();
  ASSERT_TRUE(claimed);
  EXPECT_EQ(claimed->id, job.id);
  EXPECT_EQ(claimed->state, "running");
  EXPECT_EQ(claimed->attempts, 1);
  EXPECT_FALSE(jobs_.claimNext());
  EXPECT_TRUE(jobs_.recordProgress(job.id, 1, 0.5, "iteration", "{\"iteration\":1}"));
  JobOutcome outcome;
  outcome.state = "succeeded";
  outcome.result = "{\"lap_time_s\":19.3}";
  outcome.files.push_back({"raceline.json", "application/json", "{}", "abc"});
  outcome.lap_times_s = {19.3};
  EXPECT_TRUE(jobs_.finish(job.id, 1, outcome));
  const auto done = jobs_.find(job.id);
  EXPECT_EQ(done->state, "succeeded");
  EXPECT_DOUBLE_EQ(done->progress, 1.0);
  EXPECT_TRUE(done->finished_at);
  EXPECT_EQ(jobs_.file(job.id, "raceline.json")->sha256, "abc");
  EXPECT_EQ(eventKinds(job.id),
            (std::vector<std::string>{"queued", "started", "iteration", "succeeded"}));
  const auto laps = jobs_.lapTimes(track_id_, vehicle_id_, 10);
  ASSERT_EQ(laps.size(), 1u);
  EXPECT_DOUBLE_EQ(laps[0].lap_time_s, 19.3);
  EXPECT_EQ(jobs_.latestSucceededLto(track_id_, vehicle_id_)->id, job.id);
}

TEST_F(JobStoreTest, StaleAttemptCannotWrite) {
  const auto job = jobs_.create(newJob()).first;
  jobs_.claimNext();
  jobs_.requeueOrFail(job.id, 1, "worker died");
  EXPECT_FALSE(jobs_.recordProgress(job.id, 1, 0.5, "iteration", "{}"));
  JobOutcome outcome;
  outcome.state = "succeeded";
  EXPECT_FALSE(jobs_.finish(job.id, 1, outcome));
  EXPECT_EQ(jobs_.find(job.id)->state, "queued");
  EXPECT_TRUE(jobs_.file(job.id, "x") == std::nullopt);
}

TEST_F(JobStoreTest, RetriesUntilMaxAttemptsThenFailsWithReason) {
  const auto job = jobs_.create(newJob()).first;
  jobs_.claimNext();
  jobs_.requeueOrFail(job.id, 1, "worker process killed by signal 9");
  EXPECT_EQ(jobs_.find(job.id)->state, "queued");
  EXPECT_EQ(jobs_.claimNext()->attempts, 2);
  jobs_.requeueOrFail(job.id, 2, "worker process killed by signal 9");
  const auto failed = jobs_.find(job.id);
  EXPECT_EQ(failed->state, "failed");
  EXPECT_NE(failed->error->find("killed by signal 9"), std::string::npos);
  EXPECT_NE(failed->error->find("no retries left"), std::string::npos);
  EXPECT_EQ(eventKinds(job.id).back(), "failed");
}

TEST_F(JobStoreTest, RecoverInterruptedRequeuesRunningJobs) {
  const auto a = jobs_.create(newJob()).first;
  const auto b = jobs_.create(newJob()).first;
  jobs_.claimNext();
  EXPECT_EQ(jobs_.recoverInterrupted(), 1);
  EXPECT_EQ(jobs_.find(a.id)->state, "queued");
  EXPECT_EQ(jobs_.find(b.id)->state, "queued");
  EXPECT_EQ(jobs_.recoverInterrupted(), 0);
}

TEST_F(JobStoreTest, HandBackDoesNotSpendTheAttempt) {
  const auto job = jobs_.create(newJob()).first;
  jobs_.claimNext();
  jobs_.handBack(job.id, 1, "shutdown");
  const auto back = jobs_.find(job.id);
  EXPECT_EQ(back->state, "queued");
  EXPECT_EQ(back->attempts, 0);
}

TEST_F(JobStoreTest, IdempotencyKeyReplaysOrConflicts) {
  const auto [first, created] = jobs_.create(newJob("k1"));
  EXPECT_TRUE(created);
  const auto [again, created_again] = jobs_.create(newJob("k1"));
  EXPECT_FALSE(created_again);
  EXPECT_EQ(again.id, first.id);
  NewJob different = newJob("k1");
  different.request_sha256 = "r2";
  EXPECT_THROW(jobs_.create(different), IdempotencyConflict);
  EXPECT_EQ(jobs_.list({}, std::nullopt, 10).size(), 1u);
}

TEST_F(JobStoreTest, CancelQueuedAtOnceRunningByFlag) {
  const auto claimed = jobs_.create(newJob()).first;
  const auto waiting = jobs_.create(newJob()).first;
  jobs_.claimNext();  // takes the oldest
  jobs_.requestCancel(waiting.id);
  EXPECT_EQ(jobs_.find(waiting.id)->state, "cancelled");
  EXPECT_TRUE(jobs_.runningWithCancelRequest().empty());
  jobs_.requestCancel(claimed.id);
  EXPECT_EQ(jobs_.find(claimed.id)->state, "running");
  ASSERT_EQ(jobs_.runningWithCancelRequest().size(), 1u);
  EXPECT_FALSE(jobs_.requestCancel(9999));
}

TEST_F(JobStoreTest, CancelRequestedBeforeALostAttemptEndsCancelledNotQueued) {
  // Issue 14 #8: a running job whose cancel the worker never saw (server kill -9) must not be
  // re-queued: claimNext skips cancel_requested, so it would stay queued for ever.
  const std::int64_t id = jobs_.create(newJob()).first.id;
  ASSERT_TRUE(jobs_.claimNext());
  jobs_.requestCancel(id);
  EXPECT_EQ(jobs_.recoverInterrupted(), 1);
  const auto job = jobs_.find(id);
  EXPECT_EQ(job->state, "cancelled");
  EXPECT_TRUE(job->finished_at);
  EXPECT_EQ(eventKinds(id), (std::vector<std::string>{"queued", "started", "cancelled"}));
  EXPECT_EQ(jobs_.countByState()["queued"], 0);

  // The same through a worker crash and through a graceful hand-back.
  const std::int64_t crashed = jobs_.create(newJob()).first.id;
  ASSERT_TRUE(jobs_.claimNext());
  jobs_.requestCancel(crashed);
  jobs_.requeueOrFail(crashed, 1, "worker process killed by signal 9");
  EXPECT_EQ(jobs_.find(crashed)->state, "cancelled");
  const std::int64_t handed = jobs_.create(newJob()).first.id;
  ASSERT_TRUE(jobs_.claimNext());
  jobs_.requestCancel(handed);
  jobs_.handBack(handed, 1, "shutdown");
  EXPECT_EQ(jobs_.find(handed)->state, "cancelled");
}

TEST_F(JobStoreTest, StrandedQueuedCancelledRowsAreCancelledAtStartUp) {
  const std::int64_t id = jobs_.create(newJob()).first.id;
  db_.execute("UPDATE jobs SET cancel_requested = 1 WHERE id = " + std::to_string(id));
  EXPECT_EQ(jobs_.recoverInterrupted(), 0);
  EXPECT_EQ(jobs_.find(id)->state, "cancelled");
}

TEST_F(JobStoreTest, ProgressWriterSurvivesALockAndSkipsNotFails) {
  // Issue 14 #9: the worker's own connection with a short busy timeout; another connection
  // holds the write lock past all retries, then lets go.
  const std::int64_t id = jobs_.create(newJob()).first.id;
  ASSERT_TRUE(jobs_.claimNext());
  Database worker_db(dir_.file("jobs.db"), 20);
  JobStore worker_jobs(worker_db);
  ProgressWriter writer(worker_jobs, id, 1, 2);
  {
    Database other(dir_.file("jobs.db"));
    WriteTransaction lock(other);
    EXPECT_TRUE(writer.write(0.1, "iteration", "{}"));  // no throw: skipped
    EXPECT_EQ(writer.skipped(), 1);
    EXPECT_FALSE(writer.cancelRequested());  // WAL readers are not blocked; flag not set
  }
  EXPECT_TRUE(writer.write(0.2, "iteration", "{}"));
  EXPECT_EQ(writer.skipped(), 1);
  EXPECT_DOUBLE_EQ(jobs_.find(id)->progress, 0.2);
  jobs_.requestCancel(id);
  std::this_thread::sleep_for(std::chrono::milliseconds(210));
  EXPECT_TRUE(writer.cancelRequested());
  // A stale attempt still stops the worker.
  ProgressWriter stale(worker_jobs, id, 7);
  EXPECT_FALSE(stale.write(0.3, "iteration", "{}"));
}

TEST_F(JobStoreTest, UnknownTrackIsAConstraintError) {
  NewJob j = newJob();
  j.track_id = 4242;
  try {
    jobs_.create(j);
    FAIL();
  } catch (const StorageError& e) {
    EXPECT_TRUE(e.isConstraint());
  }
  EXPECT_TRUE(jobs_.list({}, std::nullopt, 10).empty());
}

TEST_F(JobStoreTest, ConcurrentClaimsTakeEachJobOnce) {
  constexpr int kJobs = 40;
  for (int i = 0; i < kJobs; ++i) jobs_.create(newJob());
  std::mutex mutex;
  std::multiset<std::int64_t> claimed;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      Database own(dir_.file("jobs.db"));  // one connection per thread
      JobStore store(own);
      while (auto job = store.claimNext()) {
        std::lock_guard<std::mutex> lock(mutex);
        claimed.insert(job->id);
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(claimed.size(), static_cast<std::size_t>(kJobs));
  EXPECT_EQ(std::set<std::int64_t>(claimed.begin(), claimed.end()).size(),
            static_cast<std::size_t>(kJobs));
}

TEST_F(JobStoreTest, ListFiltersAndPages) {
  for (int i = 0; i < 3; ++i) jobs_.create(newJob());
  jobs_.claimNext();
  JobFilter running;
  running.state = "running";
  EXPECT_EQ(jobs_.list(running, std::nullopt, 10).size(), 1u);
  JobFilter sims;
  sims.type = "sim";
  EXPECT_TRUE(jobs_.list(sims, std::nullopt, 10).empty());
  const auto page1 = jobs_.list({}, std::nullopt, 2);
  const auto page2 = jobs_.list({}, page1.back().id, 2);
  ASSERT_EQ(page1.size(), 2u);
  ASSERT_EQ(page2.size(), 1u);
  EXPECT_LT(page2[0].id, page1[1].id);
  EXPECT_EQ(jobs_.countByState().at("queued"), 2);
}

}  // namespace
}  // namespace pitwall::storage
