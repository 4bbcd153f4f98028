#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "storage/job_store.hpp"
#include "storage/migrations.hpp"
#include "storage/progress_writer.hpp"
#include "storage/track_store.hpp"
#include "storage/vehicle_store.hpp"
#include "tests/service/sample_records.hpp"
#include "tests/service/storage_engine_fixture.hpp"

namespace pitwall::storage {
namespace {

using pitwall::testing::Engine;

TEST(JobState, NamesAreTheStoredFormatAndRoundTrip) {
  const std::vector<std::string> names = {"queued", "running", "succeeded", "failed", "cancelled"};
  ASSERT_EQ(kJobStates.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(jobStateName(kJobStates[i]), names[i]);
    EXPECT_EQ(parseJobState(names[i]), kJobStates[i]);
    // The API writes a state as its name, not as the enum's number.
    EXPECT_EQ(nlohmann::json(kJobStates[i]), names[i]);
  }
  for (const char* bad : {"", "Queued", "done", "succeeded "}) {
    EXPECT_FALSE(parseJobState(bad)) << bad;
  }
  EXPECT_FALSE(isFinal(JobState::Queued));
  EXPECT_FALSE(isFinal(JobState::Running));
  EXPECT_TRUE(isFinal(JobState::Succeeded));
  EXPECT_TRUE(isFinal(JobState::Failed));
  EXPECT_TRUE(isFinal(JobState::Cancelled));
}

class JobStoreTest : public pitwall::testing::StorageEngineTest {
 protected:
  void SetUp() override {
    StorageEngineTest::SetUp();
    if (IsSkipped()) return;
    jobs_ = std::make_unique<JobStore>(db());
    track_id_ = TrackStore(db()).insert(pitwall::testing::sampleTrack()).id;
    vehicle_id_ = VehicleStore(db()).ensureDefault("car", "{}");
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
    for (const JobEvent& e : jobs().eventsAfter(id, 0, 1000)) {
      EXPECT_EQ(e.seq, expected++) << "event ids have a gap";
      kinds.push_back(e.kind);
    }
    return kinds;
  }

  JobStore& jobs() { return *jobs_; }

  std::unique_ptr<JobStore> jobs_;
  std::int64_t track_id_ = 0;
  std::int64_t vehicle_id_ = 0;
};

TEST_P(JobStoreTest, LifecycleWritesStateAndEventsTogether) {
  const auto [job, created] = jobs().create(newJob());
  EXPECT_TRUE(created);
  EXPECT_EQ(job.state, JobState::Queued);
  const auto claimed = jobs().claimNext();
  ASSERT_TRUE(claimed);
  EXPECT_EQ(claimed->id, job.id);
  EXPECT_EQ(claimed->state, JobState::Running);
  EXPECT_EQ(claimed->attempts, 1);
  EXPECT_FALSE(jobs().claimNext());
  EXPECT_TRUE(jobs().recordProgress(job.id, 1, 0.5, "iteration", "{\"iteration\":1}"));
  JobOutcome outcome;
  outcome.state = JobState::Succeeded;
  outcome.result = "{\"lap_time_s\":19.3}";
  outcome.files.push_back({"raceline.json", "application/json", "{}", "abc"});
  outcome.lap_times_s = {19.3};
  EXPECT_TRUE(jobs().finish(job.id, 1, outcome));
  const auto done = jobs().find(job.id);
  EXPECT_EQ(done->state, JobState::Succeeded);
  EXPECT_DOUBLE_EQ(done->progress, 1.0);
  EXPECT_TRUE(done->finished_at);
  EXPECT_EQ(jobs().file(job.id, "raceline.json")->sha256, "abc");
  EXPECT_EQ(eventKinds(job.id),
            (std::vector<std::string>{"queued", "started", "iteration", "succeeded"}));
  const auto laps = jobs().lapTimes(track_id_, vehicle_id_, 10);
  ASSERT_EQ(laps.size(), 1u);
  EXPECT_DOUBLE_EQ(laps[0].lap_time_s, 19.3);
  EXPECT_EQ(jobs().latestSucceededLto(track_id_, vehicle_id_)->id, job.id);
}

TEST_P(JobStoreTest, StaleAttemptCannotWrite) {
  const auto job = jobs().create(newJob()).first;
  jobs().claimNext();
  jobs().requeueOrFail(job.id, 1, "worker died");
  EXPECT_FALSE(jobs().recordProgress(job.id, 1, 0.5, "iteration", "{}"));
  JobOutcome outcome;
  outcome.state = JobState::Succeeded;
  EXPECT_FALSE(jobs().finish(job.id, 1, outcome));
  EXPECT_EQ(jobs().find(job.id)->state, JobState::Queued);
  EXPECT_TRUE(jobs().file(job.id, "x") == std::nullopt);
}

TEST_P(JobStoreTest, FinishRefusesAnOutcomeThatIsNotFinal) {
  const auto job = jobs().create(newJob()).first;
  jobs().claimNext();
  JobOutcome outcome;
  for (JobState state : {JobState::Queued, JobState::Running}) {
    outcome.state = state;
    try {
      jobs().finish(job.id, 1, outcome);
      ADD_FAILURE() << "finished as " << jobStateName(state);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string(jobStateName(state))), std::string::npos)
          << e.what();
    }
  }
  // Nothing was written: the attempt still runs and can end.
  EXPECT_EQ(jobs().find(job.id)->state, JobState::Running);
  EXPECT_EQ(eventKinds(job.id), (std::vector<std::string>{"queued", "started"}));
  outcome.state = JobState::Failed;
  EXPECT_TRUE(jobs().finish(job.id, 1, outcome));
  EXPECT_EQ(jobs().find(job.id)->state, JobState::Failed);
}

TEST_P(JobStoreTest, RetriesUntilMaxAttemptsThenFailsWithReason) {
  const auto job = jobs().create(newJob()).first;
  jobs().claimNext();
  jobs().requeueOrFail(job.id, 1, "worker process killed by signal 9");
  EXPECT_EQ(jobs().find(job.id)->state, JobState::Queued);
  EXPECT_EQ(jobs().claimNext()->attempts, 2);
  jobs().requeueOrFail(job.id, 2, "worker process killed by signal 9");
  const auto failed = jobs().find(job.id);
  EXPECT_EQ(failed->state, JobState::Failed);
  EXPECT_NE(failed->error->find("killed by signal 9"), std::string::npos);
  EXPECT_NE(failed->error->find("no retries left"), std::string::npos);
  EXPECT_EQ(eventKinds(job.id).back(), "failed");
}

TEST_P(JobStoreTest, RecoverInterruptedRequeuesRunningJobs) {
  const auto a = jobs().create(newJob()).first;
  const auto b = jobs().create(newJob()).first;
  jobs().claimNext();
  EXPECT_EQ(jobs().recoverInterrupted(), 1);
  EXPECT_EQ(jobs().find(a.id)->state, JobState::Queued);
  EXPECT_EQ(jobs().find(b.id)->state, JobState::Queued);
  EXPECT_EQ(jobs().recoverInterrupted(), 0);
}

TEST_P(JobStoreTest, HandBackDoesNotSpendTheAttempt) {
  const auto job = jobs().create(newJob()).first;
  jobs().claimNext();
  jobs().handBack(job.id, 1, "shutdown");
  const auto back = jobs().find(job.id);
  EXPECT_EQ(back->state, JobState::Queued);
  EXPECT_EQ(back->attempts, 0);
}

TEST_P(JobStoreTest, IdempotencyKeyReplaysOrConflicts) {
  const auto [first, created] = jobs().create(newJob("k1"));
  EXPECT_TRUE(created);
  const auto [again, created_again] = jobs().create(newJob("k1"));
  EXPECT_FALSE(created_again);
  EXPECT_EQ(again.id, first.id);
  NewJob different = newJob("k1");
  different.request_sha256 = "r2";
  EXPECT_THROW(jobs().create(different), IdempotencyConflict);
  EXPECT_EQ(jobs().list({}, std::nullopt, 10).size(), 1u);
}

TEST_P(JobStoreTest, CancelQueuedAtOnceRunningByFlag) {
  const auto claimed = jobs().create(newJob()).first;
  const auto waiting = jobs().create(newJob()).first;
  jobs().claimNext();  // takes the oldest
  jobs().requestCancel(waiting.id);
  EXPECT_EQ(jobs().find(waiting.id)->state, JobState::Cancelled);
  EXPECT_TRUE(jobs().runningWithCancelRequest().empty());
  jobs().requestCancel(claimed.id);
  EXPECT_EQ(jobs().find(claimed.id)->state, JobState::Running);
  ASSERT_EQ(jobs().runningWithCancelRequest().size(), 1u);
  EXPECT_FALSE(jobs().requestCancel(9999));
}

TEST_P(JobStoreTest, CancelRequestedBeforeALostAttemptEndsCancelledNotQueued) {
  // Issue 14 #8: a running job whose cancel the worker never saw (server kill -9) must not be
  // re-queued: claimNext skips cancel_requested, so it would stay queued for ever.
  const std::int64_t id = jobs().create(newJob()).first.id;
  ASSERT_TRUE(jobs().claimNext());
  jobs().requestCancel(id);
  EXPECT_EQ(jobs().recoverInterrupted(), 1);
  const auto job = jobs().find(id);
  EXPECT_EQ(job->state, JobState::Cancelled);
  EXPECT_TRUE(job->finished_at);
  EXPECT_EQ(eventKinds(id), (std::vector<std::string>{"queued", "started", "cancelled"}));
  EXPECT_EQ(jobs().countByState()["queued"], 0);

  // The same through a worker crash and through a graceful hand-back.
  const std::int64_t crashed = jobs().create(newJob()).first.id;
  ASSERT_TRUE(jobs().claimNext());
  jobs().requestCancel(crashed);
  jobs().requeueOrFail(crashed, 1, "worker process killed by signal 9");
  EXPECT_EQ(jobs().find(crashed)->state, JobState::Cancelled);
  const std::int64_t handed = jobs().create(newJob()).first.id;
  ASSERT_TRUE(jobs().claimNext());
  jobs().requestCancel(handed);
  jobs().handBack(handed, 1, "shutdown");
  EXPECT_EQ(jobs().find(handed)->state, JobState::Cancelled);
}

TEST_P(JobStoreTest, StrandedQueuedCancelledRowsAreCancelledAtStartUp) {
  const std::int64_t id = jobs().create(newJob()).first.id;
  db().execute("UPDATE jobs SET cancel_requested = 1 WHERE id = " + std::to_string(id));
  EXPECT_EQ(jobs().recoverInterrupted(), 0);
  EXPECT_EQ(jobs().find(id)->state, JobState::Cancelled);
}

TEST_P(JobStoreTest, ProgressWriterSurvivesALockAndSkipsNotFails) {
  // Issue 14 #9: the worker's own connection with a short busy (lock) timeout; another
  // connection holds the write lock (SQLite) or the job's row lock (PostgreSQL) past all
  // retries, then lets go.
  const std::int64_t id = jobs().create(newJob()).first.id;
  ASSERT_TRUE(jobs().claimNext());
  const auto worker_db = connect(20);
  JobStore worker_jobs(*worker_db);
  ProgressWriter writer(worker_jobs, id, 1, 2);
  {
    const auto other = connect();
    WriteTransaction lock(*other);
    other->execute("UPDATE jobs SET progress = progress WHERE id = " + std::to_string(id));
    EXPECT_TRUE(writer.write(0.1, "iteration", "{}"));  // no throw: skipped
    EXPECT_EQ(writer.skipped(), 1);
    EXPECT_FALSE(writer.cancelRequested());  // readers are not blocked; flag not set
  }
  EXPECT_TRUE(writer.write(0.2, "iteration", "{}"));
  EXPECT_EQ(writer.skipped(), 1);
  EXPECT_DOUBLE_EQ(jobs().find(id)->progress, 0.2);
  jobs().requestCancel(id);
  std::this_thread::sleep_for(std::chrono::milliseconds(210));
  EXPECT_TRUE(writer.cancelRequested());
  // A stale attempt still stops the worker.
  ProgressWriter stale(worker_jobs, id, 7);
  EXPECT_FALSE(stale.write(0.3, "iteration", "{}"));
}

TEST_P(JobStoreTest, UnknownTrackIsAConstraintError) {
  NewJob j = newJob();
  j.track_id = 4242;
  try {
    jobs().create(j);
    FAIL();
  } catch (const StorageError& e) {
    EXPECT_TRUE(e.isConstraint());
  }
  EXPECT_TRUE(jobs().list({}, std::nullopt, 10).empty());
}

TEST_P(JobStoreTest, ConcurrentClaimsTakeEachJobOnce) {
  constexpr int kJobs = 40;
  for (int i = 0; i < kJobs; ++i) jobs().create(newJob());
  std::mutex mutex;
  std::multiset<std::int64_t> claimed;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      const auto own = connect();  // one connection per thread
      JobStore store(*own);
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

TEST_P(JobStoreTest, ClaimsTakeTurnsAcrossClients) {
  const auto create = [&](const std::string& client) {
    NewJob j = newJob();
    j.client = client;
    return jobs().create(j).first.id;
  };
  std::vector<std::int64_t> a;
  for (int i = 0; i < 4; ++i) a.push_back(create("token:a"));
  const std::int64_t b1 = create("token:b");
  const std::int64_t b2 = create("token:b");
  const std::int64_t c1 = create("addr:10.0.0.3");
  std::vector<std::int64_t> order;
  while (auto job = jobs().claimNext()) order.push_back(job->id);
  // Round robin, FIFO within a client.
  EXPECT_EQ(order, (std::vector<std::int64_t>{a[0], b1, c1, a[1], b2, a[2], a[3]}));
  // A client that comes while another's jobs run takes its turn at the head of the queue.
  for (int i = 0; i < 3; ++i) create("token:a");
  ASSERT_TRUE(jobs().claimNext());  // a's first
  const std::int64_t late = create("token:late");
  const std::int64_t a_next = jobs().claimNext()->id;  // a's second, queued before at that turn
  EXPECT_NE(a_next, late);
  EXPECT_EQ(jobs().claimNext()->id, late);
}

TEST_P(JobStoreTest, TheQueueQuotaCountsTheClientsQueuedJobsOnly) {
  NewJob j = newJob();
  j.client = "token:a";
  j.max_queued = 2;
  jobs().create(j);
  jobs().create(j);
  try {
    jobs().create(j);
    FAIL() << "a third queued job was accepted";
  } catch (const QueueQuotaExceeded& e) {
    EXPECT_EQ(e.queued(), 2);
    EXPECT_EQ(e.limit(), 2);
  }
  NewJob other = j;
  other.client = "token:b";
  EXPECT_TRUE(jobs().create(other).second);
  // A started job is no longer queued.
  ASSERT_TRUE(jobs().claimNext());
  EXPECT_TRUE(jobs().create(j).second);
}

TEST_P(JobStoreTest, RacersWithOneNewKeyCreateOneJob) {
  constexpr int kRacers = 8;
  for (int round = 0; round < 5; ++round) {
    const std::string key = "race-" + std::to_string(round);
    std::mutex mutex;
    std::vector<std::pair<std::int64_t, bool>> results;
    std::vector<std::thread> threads;
    std::atomic<int> failures{0};
    for (int t = 0; t < kRacers; ++t) {
      threads.emplace_back([&] {
        try {
          const auto own = connect();
          JobStore store(*own);
          NewJob j = newJob(key);
          j.client = "token:a";
          j.max_queued = 1000;
          const auto [job, created] = store.create(j);
          std::lock_guard<std::mutex> lock(mutex);
          results.emplace_back(job.id, created);
        } catch (const std::exception& e) {
          ++failures;
          ADD_FAILURE() << e.what();
        }
      });
    }
    for (auto& t : threads) t.join();
    EXPECT_EQ(failures, 0);
    ASSERT_EQ(results.size(), static_cast<std::size_t>(kRacers));
    int created = 0;
    for (const auto& [id, was_created] : results) {
      created += was_created ? 1 : 0;
      EXPECT_EQ(id, results[0].first);
    }
    EXPECT_EQ(created, 1) << "round " << round;
  }
}

TEST_P(JobStoreTest, ListFiltersAndPages) {
  for (int i = 0; i < 3; ++i) jobs().create(newJob());
  jobs().claimNext();
  JobFilter running;
  running.state = JobState::Running;
  EXPECT_EQ(jobs().list(running, std::nullopt, 10).size(), 1u);
  JobFilter sims;
  sims.type = "sim";
  EXPECT_TRUE(jobs().list(sims, std::nullopt, 10).empty());
  const auto page1 = jobs().list({}, std::nullopt, 2);
  const auto page2 = jobs().list({}, page1.back().id, 2);
  ASSERT_EQ(page1.size(), 2u);
  ASSERT_EQ(page2.size(), 1u);
  EXPECT_LT(page2[0].id, page1[1].id);
  EXPECT_EQ(jobs().countByState().at("queued"), 2);
}

TEST_P(JobStoreTest, AnExpiredLeaseIsRequeuedAndItsNodeCanNoLongerWrite) {
  using std::chrono::milliseconds;
  const std::int64_t id = jobs().create(newJob()).first.id;
  const auto first = jobs().claimNext("node-a", milliseconds(150));
  ASSERT_TRUE(first);
  EXPECT_EQ(*first->worker_node, "node-a");
  EXPECT_EQ(jobs().requeueExpiredLeases(), 0);  // still held
  std::this_thread::sleep_for(milliseconds(250));
  EXPECT_EQ(jobs().requeueExpiredLeases(), 1);
  const auto requeued = jobs().find(id);
  EXPECT_EQ(requeued->state, JobState::Queued);
  EXPECT_EQ(requeued->attempts, 1);  // the lost attempt counts
  EXPECT_NE(requeued->error->find("node-a"), std::string::npos) << *requeued->error;
  const auto second = jobs().claimNext("node-b", std::chrono::seconds(30));
  ASSERT_TRUE(second);
  EXPECT_EQ(second->attempts, 2);
  EXPECT_EQ(*second->worker_node, "node-b");
  // node-a's worker wakes up: nothing it writes lands.
  EXPECT_FALSE(jobs().renewLease(id, 1, milliseconds(1000)));
  EXPECT_FALSE(jobs().recordProgress(id, 1, 0.9, "iteration", "{}"));
  JobOutcome outcome;
  outcome.state = JobState::Succeeded;
  outcome.files.push_back({"raceline.csv", "text/csv", "stale", "x"});
  EXPECT_FALSE(jobs().finish(id, 1, outcome));
  EXPECT_FALSE(jobs().file(id, "raceline.csv"));
  EXPECT_TRUE(jobs().renewLease(id, 2, milliseconds(1000)));
  EXPECT_TRUE(jobs().finish(id, 2, outcome));
  EXPECT_EQ(eventKinds(id),
            (std::vector<std::string>{"queued", "started", "requeued", "started", "succeeded"}));
}

TEST_P(JobStoreTest, ARenewedLeaseIsNotRequeuedAndLastAttemptFails) {
  using std::chrono::milliseconds;
  const std::int64_t id = jobs().create(newJob()).first.id;  // max_attempts 2
  // Leases of 2 s renewed every 0.5 s for 2.5 s: the job outlives its first lease only by the
  // renewals, and each renewal comes 1.5 s early, which a loaded machine under the sanitizers
  // needs (with 0.2 s leases renewed every 0.1 s a renewal once came too late there).
  ASSERT_TRUE(jobs().claimNext("node-a", milliseconds(2000)));
  for (int i = 0; i < 5; ++i) {
    std::this_thread::sleep_for(milliseconds(500));
    ASSERT_TRUE(jobs().renewLease(id, 1, milliseconds(2000)));
    EXPECT_EQ(jobs().requeueExpiredLeases(), 0);
  }
  EXPECT_EQ(jobs().find(id)->state, JobState::Running);
  std::this_thread::sleep_for(milliseconds(2300));
  EXPECT_EQ(jobs().requeueExpiredLeases(), 1);
  ASSERT_TRUE(jobs().claimNext("node-b", milliseconds(50)));
  std::this_thread::sleep_for(milliseconds(150));
  EXPECT_EQ(jobs().requeueExpiredLeases(), 1);
  const auto failed = jobs().find(id);
  EXPECT_EQ(failed->state, JobState::Failed);
  EXPECT_NE(failed->error->find("no retries left"), std::string::npos) << *failed->error;
}

TEST_P(JobStoreTest, RecoveryAtStartUpTakesOnlyThisNodesJobs) {
  const std::int64_t mine = jobs().create(newJob()).first.id;
  const std::int64_t theirs = jobs().create(newJob()).first.id;
  ASSERT_EQ(jobs().claimNext("me", std::chrono::seconds(30))->id, mine);
  ASSERT_EQ(jobs().claimNext("other", std::chrono::seconds(30))->id, theirs);
  EXPECT_EQ(jobs().recoverInterrupted("me"), 1);
  EXPECT_EQ(jobs().find(mine)->state, JobState::Queued);
  EXPECT_EQ(jobs().find(theirs)->state, JobState::Running);  // its node is alive and renewing
}

INSTANTIATE_TEST_SUITE_P(Engines, JobStoreTest, ::testing::Values(Engine::Sqlite, Engine::Postgres),
                         pitwall::testing::engineName);

}  // namespace
}  // namespace pitwall::storage
