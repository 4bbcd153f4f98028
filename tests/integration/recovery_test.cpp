// Crash safety and shutdown: kill -9 of the server or of a worker, SIGTERM.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>

#include <atomic>
#include <thread>

#include "storage/sqlite_database.hpp"
#include "tests/integration/server_fixture.hpp"

namespace pitwall::testing {
namespace {

// Long enough that the first iteration event comes well before the end, short enough to rerun.
constexpr int kNodes = 1500;

class RecoveryTest : public FsgServerTest {
 protected:
  std::int64_t submitRunning() {
    const json job = submitJob(
        client(), {{"type", "lto"}, {"track_id", track_id_}, {"options", {{"nodes", kNodes}}}});
    const std::int64_t id = job["id"].get<std::int64_t>();
    waitForFirstIteration(port(), id);
    return id;
  }

  // Events of a finished job by kind, in order.
  std::vector<std::string> eventKinds(std::int64_t id) {
    std::vector<std::string> kinds;
    for (const SseEvent& e : readEvents(port(), id).events) {
      if (e.event != "iteration") kinds.push_back(e.event);
    }
    return kinds;
  }
};

TEST_F(RecoveryTest, ServerKilledMidJobRestartsAndTheJobCompletesOnASecondAttempt) {
  const auto v = client().Post("/v1/vehicles", json{{"name", "kept"}, {"mass_kg", 200}}.dump(),
                               "application/json");
  ASSERT_TRUE(v && v->status == 201) << describe(v);
  const std::int64_t id = submitRunning();
  const json running = getJob(client(), id);
  ASSERT_EQ(running["state"], "running");
  const pid_t worker = static_cast<pid_t>(
      waitForJob(client(), id,
                 [](const json& j) { return j["worker_pid"].is_number(); })["worker_pid"]
          .get<int>());

  server().kill9();
  // The worker dies with its server (PR_SET_PDEATHSIG), so it cannot write into the restarted one.
  EXPECT_TRUE(waitForProcessGone(worker, std::chrono::seconds(20))) << "worker " << worker;

  start();
  const json job = waitForTerminal(client(), id);
  EXPECT_EQ(job["state"], "succeeded") << job.dump();
  EXPECT_EQ(job["attempts"], 2) << job.dump();
  EXPECT_GT(job["result"]["lap_time_s"].get<double>(), 10.0);
  const auto line = client().Get("/v1/jobs/" + std::to_string(id) + "/raceline");
  EXPECT_TRUE(line && line->status == 200) << describe(line);

  // Nothing uploaded is lost.
  const json tracks = listItems(client(), "/v1/tracks");
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0]["id"], track_id_);
  const json vehicles = listItems(client(), "/v1/vehicles");
  ASSERT_EQ(vehicles.size(), 2u);
  EXPECT_EQ(vehicles[0]["name"], "kept");

  const std::vector<std::string> kinds = eventKinds(id);
  const std::vector<std::string> want = {"queued", "started", "requeued", "started", "succeeded"};
  EXPECT_EQ(kinds, want);
}

TEST_F(RecoveryTest, WorkerKilledMidJobIsRequeuedAndTheJobCompletes) {
  const std::int64_t id = submitRunning();
  const json running =
      waitForJob(client(), id, [](const json& j) { return j["worker_pid"].is_number(); });
  const pid_t worker = static_cast<pid_t>(running["worker_pid"].get<int>());
  ASSERT_GT(worker, 1);
  ASSERT_NE(worker, server().pid());
  ASSERT_EQ(::kill(worker, SIGKILL), 0);

  const json job = waitForTerminal(client(), id);
  EXPECT_EQ(job["state"], "succeeded") << job.dump();
  EXPECT_EQ(job["attempts"], 2) << job.dump();
  const std::vector<std::string> want = {"queued", "started", "requeued", "started", "succeeded"};
  EXPECT_EQ(eventKinds(id), want);
  bool reason_seen = false;
  for (const SseEvent& e : readEvents(port(), id).events) {
    if (e.event == "requeued") {
      const json data = json::parse(e.data);
      EXPECT_NE(data["reason"].get<std::string>().find("signal 9"), std::string::npos) << e.data;
      reason_seen = true;
    }
  }
  EXPECT_TRUE(reason_seen);
}

TEST_F(RecoveryTest, WorkerKilledOnEveryAttemptFailsTheJobWithTheReason) {
  start({"--max-attempts", "2"});
  const json created = submitJob(
      client(), {{"type", "lto"}, {"track_id", track_id_}, {"options", {{"nodes", kNodes}}}});
  const std::int64_t id = created["id"].get<std::int64_t>();
  for (int attempt = 1; attempt <= 2; ++attempt) {
    const json running = waitForJob(client(), id, [attempt](const json& j) {
      return j["attempts"] == attempt && j["state"] == "running" && j["worker_pid"].is_number();
    });
    ASSERT_TRUE(running["worker_pid"].is_number()) << running.dump();
    ::kill(static_cast<pid_t>(running["worker_pid"].get<int>()), SIGKILL);
  }
  const json job = waitForTerminal(client(), id);
  EXPECT_EQ(job["state"], "failed") << job.dump();
  EXPECT_EQ(job["attempts"], 2);
  ASSERT_TRUE(job["error"].is_string()) << job.dump();
  EXPECT_NE(job["error"].get<std::string>().find("no retries left"), std::string::npos)
      << job.dump();
}

TEST_F(RecoveryTest, CancelTheWorkerNeverSawEndsCancelledAfterTheRestart) {
  // Issue 14 #8. The worker is stopped (SIGSTOP) so it cannot see the flag, the cancel is
  // accepted, and the server dies before its 2 s kill fallback.
  const std::int64_t id = submitRunning();
  const json running =
      waitForJob(client(), id, [](const json& j) { return j["worker_pid"].is_number(); });
  const pid_t worker = static_cast<pid_t>(running["worker_pid"].get<int>());
  ASSERT_EQ(::kill(worker, SIGSTOP), 0);
  const auto cancel = client().Post("/v1/jobs/" + std::to_string(id) + "/cancel");
  ASSERT_TRUE(cancel && cancel->status < 300) << describe(cancel);
  server().kill9();
  EXPECT_TRUE(waitForProcessGone(worker, std::chrono::seconds(20))) << "worker " << worker;

  start();
  const json job = waitForTerminal(client(), id, std::chrono::seconds(30));
  EXPECT_EQ(job["state"], "cancelled") << job.dump();
  // The event stream ends (it would hang on a job stranded in the queue) with the cancel.
  const std::vector<std::string> kinds = eventKinds(id);
  ASSERT_FALSE(kinds.empty());
  EXPECT_EQ(kinds.back(), "cancelled");
  const auto metrics = client().Get("/metrics");
  ASSERT_TRUE(metrics && metrics->status == 200) << describe(metrics);
  EXPECT_NE(metrics->body.find("pitwall_queue_depth 0\n"), std::string::npos) << metrics->body;
}

TEST_F(RecoveryTest, DatabaseLockedPastTheBusyTimeoutDoesNotFailTheJob) {
  // Issue 14 #9: another process holds the write lock for 12 s, longer than the worker's 10 s
  // busy timeout, while the solve is writing progress events.
  const std::int64_t id = submitRunning();
  {
    storage::SqliteDatabase other(server().dbPath());
    storage::WriteTransaction lock(other);
    std::this_thread::sleep_for(std::chrono::seconds(12));
  }
  const json job = waitForTerminal(client(), id);
  EXPECT_EQ(job["state"], "succeeded") << job.dump();
  EXPECT_EQ(job["attempts"], 1) << job.dump();
}

TEST_F(RecoveryTest, SigtermExitsCleanlyAndHandsTheRunningJobBack) {
  // --drain 0: no time to finish, so the running job must be handed back to the queue.
  start({"--drain", "0"});
  const std::int64_t id = submitRunning();
  const std::optional<int> status = server().terminate(std::chrono::seconds(60));
  ASSERT_TRUE(status.has_value()) << "pitwall-server did not exit within 60 s of SIGTERM";
  EXPECT_TRUE(WIFEXITED(*status)) << "wait status " << *status;
  EXPECT_EQ(WEXITSTATUS(*status), 0);
  EXPECT_NE(server().stderrText().find("stopped"), std::string::npos) << server().stderrText();

  start();
  const json job = waitForTerminal(client(), id);
  EXPECT_EQ(job["state"], "succeeded") << job.dump();
  // A hand-back does not spend an attempt.
  EXPECT_EQ(job["attempts"], 1) << job.dump();
  const std::vector<std::string> want = {"queued", "started", "requeued", "started", "succeeded"};
  EXPECT_EQ(eventKinds(id), want);
}

TEST_F(RecoveryTest, SigtermWithAnOpenEventStreamStillExits) {
  start({"--drain", "0"});
  const std::int64_t id = submitRunning();
  std::atomic<bool> streaming{false};
  SseStream stream;
  std::thread follower([&] {
    stream = readEvents(
        port(), id, std::nullopt,
        [&](const SseEvent&) {
          streaming = true;
          return true;
        },
        /*may_be_cut=*/true);
  });
  while (!streaming) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const std::optional<int> status = server().terminate(std::chrono::seconds(60));
  follower.join();
  ASSERT_TRUE(status.has_value()) << "an open event stream kept the server from exiting";
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << "wait status " << *status;
  // The stream ended without a final event: the job is not finished, a client reconnects.
  EXPECT_TRUE(stream.cut || stream.ended_by_server);
  ASSERT_FALSE(stream.events.empty());
  EXPECT_FALSE(isTerminal(stream.events.back().event)) << stream.events.back().event;
}

TEST_F(RecoveryTest, JobOverItsTimeLimitIsStoppedAndFailed) {
  start({"--job-time-limit", "1"});
  const json created = submitJob(
      client(), {{"type", "lto"}, {"track_id", track_id_}, {"options", {{"nodes", 4000}}}});
  const json job = waitForTerminal(client(), created["id"].get<std::int64_t>());
  EXPECT_EQ(job["state"], "failed") << job.dump();
  ASSERT_TRUE(job["error"].is_string()) << job.dump();
  EXPECT_NE(job["error"].get<std::string>().find("time limit"), std::string::npos) << job.dump();
  EXPECT_EQ(job["attempts"], 1);
}

TEST_F(RecoveryTest, SigtermLetsARunningJobFinishWithinTheDrainTime) {
  start({"--drain", "300"});
  const std::int64_t id = submitRunning();
  const std::optional<int> status = server().terminate(std::chrono::seconds(300));
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << "wait status " << *status;
  start();
  const json job = getJob(client(), id);
  EXPECT_EQ(job["state"], "succeeded") << job.dump();
  EXPECT_EQ(job["attempts"], 1);
}

}  // namespace
}  // namespace pitwall::testing
