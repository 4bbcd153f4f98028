// Event streams across nodes wake on PostgreSQL notifications: an API node streams the events of
// a job that runs on a worker node, with both nodes polling only every few seconds, and the
// events arrive within milliseconds of their commit. When the listener's connection is cut,
// streams fall back to polling and lose nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "storage/postgres_database.hpp"
#include "tests/integration/postgres_nodes_fixture.hpp"

namespace pitwall::testing {
namespace {

// Longer than any wake-up may take, so that only a notification explains a fast one.
constexpr int kSlowPollMs = 3000;

std::int64_t nowEpochMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

struct Latencies {
  std::vector<std::int64_t> ms;  // receipt minus commit, per event, sorted
  std::int64_t at(double q) const {
    return ms.empty() ? -1 : ms[static_cast<std::size_t>(q * static_cast<double>(ms.size() - 1))];
  }
};

class StreamWakeupTest : public PostgresNodesTest {
 protected:
  // Streams the job's events on `api`, noting when each arrived (wall clock, as the database's
  // created_at); `on_event` may act on the way. Returns the stream.
  SseStream follow(const ServerProcess& api, std::int64_t id,
                   const std::function<void(const SseEvent&)>& on_event = {}) {
    return readEvents(api.port(), id, {}, [&](const SseEvent& e) {
      if (e.id) received_ms_[*e.id] = nowEpochMs();
      if (on_event) on_event(e);
      return true;
    });
  }

  // Receipt minus commit time of the events committed after `since_ms` (the stream was open
  // and waiting then; earlier ones were read at once when it opened).
  Latencies latencies(std::int64_t job_id, std::int64_t since_ms) {
    storage::PostgresDatabase db(postgres_->url());
    storage::Statement st = db.prepare(
        "SELECT seq, CAST(EXTRACT(EPOCH FROM CAST(created_at AS timestamptz)) * 1000 AS BIGINT) "
        "FROM job_events WHERE job_id = ? ORDER BY seq");
    st.bind(1, job_id);
    Latencies out;
    while (st.step()) {
      const std::int64_t committed = st.columnInt(1);
      const auto got = received_ms_.find(st.columnInt(0));
      if (committed < since_ms || got == received_ms_.end()) continue;
      // created_at is taken inside the transaction, a little before the commit: never negative
      // by more than the clock's millisecond rounding.
      out.ms.push_back(std::max<std::int64_t>(0, got->second - committed));
    }
    std::sort(out.ms.begin(), out.ms.end());
    return out;
  }

  static void report(const std::string& what, const Latencies& l) {
    std::cerr << "stream wake latency (" << what << "): " << l.ms.size() << " events, median "
              << l.at(0.5) << " ms, p90 " << l.at(0.9) << " ms, max " << l.at(1.0) << " ms\n";
  }

  std::int64_t submit(const ServerProcess& api, int nodes) {
    auto client = makeClient(api.port());
    const json track = uploadFsg(*client);
    const json job = submitJob(
        *client, {{"type", "lto"}, {"track_id", track["id"]}, {"options", {{"nodes", nodes}}}});
    return job["id"].get<std::int64_t>();
  }

  std::map<std::int64_t, std::int64_t> received_ms_;  // event id → wall clock ms
};

TEST_F(StreamWakeupTest, ApiNodeStreamsAWorkerNodesJobWithinMillisecondsNotThePollInterval) {
  const std::string poll = std::to_string(kSlowPollMs);
  ServerProcess& api = startNode("api", "api-1", {"--poll-ms", poll});
  startNode("worker", "worker-b", {"--poll-ms", poll});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // both listeners connected
  const std::int64_t id = submit(api, 400);
  const std::int64_t opened = nowEpochMs();
  const SseStream s = follow(api, id);
  ASSERT_TRUE(s.ended_by_server);
  ASSERT_FALSE(s.events.empty());
  EXPECT_EQ(s.events.back().event, "succeeded");

  const Latencies l = latencies(id, opened + 50);
  report("notify, poll " + poll + " ms", l);
  ASSERT_GE(l.ms.size(), 3u);
  // Polling every 3 s would average 1.5 s; a notification takes a few milliseconds.
  EXPECT_LT(l.at(0.5), 200) << "streams are not woken by notifications";
  EXPECT_LT(l.at(1.0), kSlowPollMs / 2);

  // The worker node claimed at once although it polls only every 3 s: it was woken.
  const json job = getJob(*makeClient(api.port()), id);
  EXPECT_EQ(job["worker_node"], "worker-b");
  storage::PostgresDatabase db(postgres_->url());
  storage::Statement st = db.prepare(
      "SELECT " + std::string(db.secondsBetweenSql("q.created_at", "s.created_at")) +
      " FROM job_events q JOIN job_events s ON s.job_id = q.job_id WHERE q.job_id = ? AND "
      "q.kind = 'queued' AND s.kind = 'started'");
  st.bind(1, id);
  ASSERT_TRUE(st.step());
  std::cerr << "queued to started: " << st.columnDouble(0) * 1000 << " ms\n";
  EXPECT_LT(st.columnDouble(0), kSlowPollMs / 2000.0) << "the worker node was not woken";
}

TEST_F(StreamWakeupTest, PollingOnlyAtTheDefaultIntervalForComparison) {
  ServerProcess& api = startNode("api", "api-1", {"--no-listen"});
  startNode("worker", "worker-b", {"--no-listen"});
  const std::int64_t id = submit(api, 400);
  const std::int64_t opened = nowEpochMs();
  const SseStream s = follow(api, id);
  ASSERT_TRUE(s.ended_by_server);
  EXPECT_EQ(s.events.back().event, "succeeded");
  const Latencies l = latencies(id, opened + 50);
  report("no-listen, poll 100 ms", l);
  ASSERT_GE(l.ms.size(), 3u);
  EXPECT_LT(l.at(0.5), 100 + 200);  // within the poll interval, with slack for a loaded machine
}

TEST_F(StreamWakeupTest, ListenerConnectionCutStreamsPollMeanwhileAndLoseNoEvent) {
  // The gap is bridged by polling (every second); the point is that nothing is lost.
  ServerProcess& api = startNode("api", "api-1", {"--poll-ms", "1000"});
  startNode("worker", "worker-b", {"--poll-ms", "1000"});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const std::int64_t id = submit(api, 4000);  // long enough to stream for seconds after the cut
  bool cut = false;
  std::int64_t cut_ms = 0;
  const SseStream s = follow(api, id, [&](const SseEvent& e) {
    if (cut || e.event != "iteration") return;
    // Every listener of both nodes: streams and claims must carry on without them.
    storage::PostgresDatabase db(postgres_->url());
    storage::Statement kill = db.prepare(
        "SELECT count(*) FROM (SELECT pg_terminate_backend(pid) FROM pg_stat_activity WHERE "
        "application_name = 'pitwall-listener') t");
    ASSERT_TRUE(kill.step());
    EXPECT_GE(kill.columnInt(0), 2) << "no listener connections found";
    cut = true;
    cut_ms = nowEpochMs();
  });
  ASSERT_TRUE(cut);
  ASSERT_TRUE(s.ended_by_server);
  EXPECT_EQ(s.events.back().event, "succeeded");
  std::int64_t expected = 1;
  for (const SseEvent& e : s.events) EXPECT_EQ(*e.id, expected++) << "gap or repeat";
  // Listening again after the first backoff (0.2 s): the events of the last stretch were
  // woken by notifications again.
  const Latencies after = latencies(id, cut_ms + 2000);
  report("after the listener reconnected", after);
  EXPECT_NE(api.stderrText().find("listener: connection"), std::string::npos);
  ASSERT_GE(after.ms.size(), 3u) << "the job ended too soon after the cut to tell";
  EXPECT_LT(after.at(0.5), 150);
}

}  // namespace
}  // namespace pitwall::testing
