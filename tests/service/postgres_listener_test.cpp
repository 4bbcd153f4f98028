// The LISTEN connection that wakes event streams and claimers across nodes: the triggers notify
// on commit, and the listener comes back by itself after the server restarts.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "storage/job_store.hpp"
#include "storage/migrations.hpp"
#include "storage/postgres_database.hpp"
#include "storage/postgres_listener.hpp"
#include "storage/track_store.hpp"
#include "storage/vehicle_store.hpp"
#include "tests/service/postgres_test_server.hpp"
#include "tests/service/sample_records.hpp"

namespace pitwall::storage {
namespace {

using pitwall::testing::PostgresTestServer;
using Note = std::pair<std::string, std::string>;  // channel, payload

// What the listener reported, for the test thread to wait on.
class Recorder {
 public:
  PostgresListener::Callbacks callbacks() {
    PostgresListener::Callbacks c;
    c.notified = [this](const std::string& channel, const std::string& payload) {
      record([&] { notes_.emplace_back(channel, payload); });
    };
    c.listening_changed = [this](bool listening) {
      record([&] { listening_.push_back(listening); });
    };
    return c;
  }
  bool waitFor(const std::function<bool(const std::vector<Note>&, const std::vector<bool>&)>& ok,
               std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return ok(notes_, listening_); });
  }
  bool waitForNote(const Note& note, std::chrono::milliseconds timeout) {
    return waitFor(
        [&](const std::vector<Note>& notes, const std::vector<bool>&) {
          for (const Note& n : notes) {
            if (n == note) return true;
          }
          return false;
        },
        timeout);
  }
  bool waitForListening(bool state, std::size_t changes, std::chrono::milliseconds timeout) {
    return waitFor(
        [&](const std::vector<Note>&, const std::vector<bool>& l) {
          return l.size() >= changes && l.back() == state;
        },
        timeout);
  }

 private:
  void record(const std::function<void()>& change) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      change();
    }
    cv_.notify_all();
  }
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Note> notes_;
  std::vector<bool> listening_;
};

class PostgresListenerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (PostgresTestServer::optedOut()) GTEST_SKIP() << "PITWALL_SKIP_POSTGRES_TESTS=1";
    server_ = std::make_unique<PostgresTestServer>();
    db_ = std::make_unique<PostgresDatabase>(server_->url());
    migrate(*db_);
    track_id_ = TrackStore(*db_).insert(pitwall::testing::sampleTrack()).id;
    vehicle_id_ = VehicleStore(*db_).ensureDefault("car", "{}");
  }
  std::int64_t createJob() {
    NewJob j;
    j.type = "lto";
    j.track_id = track_id_;
    j.vehicle_id = vehicle_id_;
    j.max_attempts = 2;
    j.request_sha256 = "r";
    return JobStore(*db_).create(j).first.id;
  }
  std::unique_ptr<PostgresListener> listen(Recorder& recorder) {
    return std::make_unique<PostgresListener>(
        server_->url(), std::vector<std::string>{"pitwall_job_events", "pitwall_jobs"},
        recorder.callbacks());
  }

  static constexpr std::chrono::milliseconds kQuick{2000};
  std::unique_ptr<PostgresTestServer> server_;
  std::unique_ptr<PostgresDatabase> db_;
  std::int64_t track_id_ = 0;
  std::int64_t vehicle_id_ = 0;
};

TEST_F(PostgresListenerTest, AQueuedJobAndItsEventsNotifyWithTheJobId) {
  Recorder recorder;
  const auto listener = listen(recorder);
  ASSERT_TRUE(recorder.waitForListening(true, 1, kQuick));
  EXPECT_TRUE(listener->listening());
  const std::string id = std::to_string(createJob());
  EXPECT_TRUE(recorder.waitForNote({"pitwall_jobs", id}, kQuick));
  EXPECT_TRUE(recorder.waitForNote({"pitwall_job_events", id}, kQuick));
}

TEST_F(PostgresListenerTest, NothingIsHeardBeforeTheTransactionCommits) {
  Recorder recorder;
  const auto listener = listen(recorder);
  ASSERT_TRUE(recorder.waitForListening(true, 1, kQuick));
  const std::string id = std::to_string(createJob());
  ASSERT_TRUE(recorder.waitForNote({"pitwall_jobs", id}, kQuick));
  ASSERT_TRUE(recorder.waitForNote({"pitwall_job_events", id}, kQuick));
  std::size_t before = 0;
  recorder.waitFor(
      [&](const std::vector<Note>& notes, const std::vector<bool>&) {
        before = notes.size();
        return true;
      },
      kQuick);
  const auto more = [&](const std::vector<Note>& notes, const std::vector<bool>&) {
    return notes.size() > before;
  };
  {
    WriteTransaction tx(*db_);
    db_->execute("INSERT INTO job_events (job_id, seq, kind, data, created_at) VALUES (" + id +
                 ", 100, 'progress', '{}', 'x')");
    // A stream woken now would find nothing in the table: the row is not visible yet.
    EXPECT_FALSE(recorder.waitFor(more, std::chrono::milliseconds(300)));
    tx.commit();
  }
  EXPECT_TRUE(recorder.waitFor(more, kQuick));
}

TEST_F(PostgresListenerTest, ServerRestartedTheListenerReconnectsAndHearsAgain) {
  Recorder recorder;
  const auto listener = listen(recorder);
  ASSERT_TRUE(recorder.waitForListening(true, 1, kQuick));
  server_->stop();
  ASSERT_TRUE(recorder.waitForListening(false, 2, kQuick)) << "the break went unnoticed";
  EXPECT_FALSE(listener->listening());
  std::this_thread::sleep_for(std::chrono::seconds(1));  // a few failed reconnects
  const auto restarted = std::chrono::steady_clock::now();
  server_->start();
  // The backoff is at most 5 s between tries.
  ASSERT_TRUE(recorder.waitForListening(true, 3, std::chrono::seconds(8)));
  std::cerr << "listening again "
            << std::chrono::duration_cast<std::chrono::milliseconds>(
                   std::chrono::steady_clock::now() - restarted)
                   .count()
            << " ms after the restart\n";
  db_ = std::make_unique<PostgresDatabase>(server_->url());
  const std::string id = std::to_string(createJob());
  EXPECT_TRUE(recorder.waitForNote({"pitwall_job_events", id}, kQuick));
  EXPECT_TRUE(recorder.waitForNote({"pitwall_jobs", id}, kQuick));
}

}  // namespace
}  // namespace pitwall::storage
