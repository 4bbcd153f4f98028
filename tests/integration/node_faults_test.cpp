// Several nodes on one PostgreSQL database, and the faults they must survive: a worker node
// killed with -9 mid-job, the database restarted mid-run, an API node killed under open streams.
#include <gtest/gtest.h>

#include <memory>
#include <set>
#include <thread>

#include "tests/integration/postgres_nodes_fixture.hpp"

namespace pitwall::testing {
namespace {

constexpr int kLongNodes = 1500;  // a solve of several seconds: time to kill things under it

class NodeFaultsTest : public PostgresNodesTest {
 protected:
  ServerProcess& startNode(const std::string& role, const std::string& name, int lease_s) {
    return PostgresNodesTest::startNode(role, name, {"--lease", std::to_string(lease_s)});
  }

  std::int64_t uploadFsgVia(const ServerProcess& api) {
    const json track = uploadFsg(*makeClient(api.port()));
    return track["id"].get<std::int64_t>();
  }

  std::int64_t submitLto(const ServerProcess& api, std::int64_t track_id, int nodes) {
    const json job =
        submitJob(*makeClient(api.port()),
                  {{"type", "lto"}, {"track_id", track_id}, {"options", {{"nodes", nodes}}}});
    return job["id"].get<std::int64_t>();
  }

  // Event kinds of a job, without the iterations.
  static std::vector<std::string> kinds(const SseStream& s) {
    std::vector<std::string> out;
    for (const SseEvent& e : s.events) {
      if (e.event != "iteration") out.push_back(e.event);
    }
    return out;
  }
};

TEST_F(NodeFaultsTest, WorkerNodeKilledMidJobTheJobFinishesOnAnotherAfterTheLease) {
  constexpr int kLease = 3;
  ServerProcess& api = startNode("api", "api-1", kLease);
  ServerProcess& worker_a = startNode("worker", "worker-a", kLease);
  const std::int64_t track = uploadFsgVia(api);
  const std::int64_t id = submitLto(api, track, kLongNodes);
  waitForFirstIteration(api.port(), id);
  auto client = makeClient(api.port());
  const json running = getJob(*client, id);
  ASSERT_EQ(running["state"], "running") << running.dump();
  EXPECT_EQ(running["worker_node"], "worker-a");
  const pid_t solver = static_cast<pid_t>(running["worker_pid"].get<int>());

  const auto killed_at = std::chrono::steady_clock::now();
  worker_a.kill9();
  EXPECT_TRUE(waitForProcessGone(solver, std::chrono::seconds(10))) << "worker process " << solver;
  startNode("worker", "worker-b", kLease);
  // The API node re-queues the job once the lease runs out; worker-b takes it.
  const json requeued = waitForJob(*client, id, [](const json& j) { return j["attempts"] == 2; });
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count();
  // The lease was last renewed at most a third of it before the kill (and waiting for the solver
  // to die, slow under ASan, is part of the wait): it cannot run out sooner than 2/3 of it.
  EXPECT_GE(waited, kLease * 2.0 / 3.0 - 0.1) << "re-queued before the lease ran out";
  const json done = waitForTerminal(*client, id);
  EXPECT_EQ(done["state"], "succeeded") << done.dump();
  EXPECT_EQ(done["attempts"], 2) << done.dump();
  EXPECT_EQ(done["worker_node"], "worker-b");
  const SseStream events = readEvents(api.port(), id);
  EXPECT_EQ(kinds(events),
            (std::vector<std::string>{"queued", "started", "requeued", "started", "succeeded"}));
  bool lease_reason = false;
  for (const SseEvent& e : events.events) {
    if (e.event == "requeued") lease_reason = e.data.find("lease") != std::string::npos;
  }
  EXPECT_TRUE(lease_reason);
  const auto line = client->Get("/v1/jobs/" + std::to_string(id) + "/raceline");
  ASSERT_TRUE(line && line->status == 200) << describe(line);
}

TEST_F(NodeFaultsTest, DatabaseRestartedMidRunNoJobLostNoneFinishedTwice) {
  ServerProcess& api = startNode("api", "api-1", 20);
  startNode("worker", "worker-a", 20);
  const std::int64_t track = uploadFsgVia(api);
  std::vector<std::int64_t> ids;
  for (int i = 0; i < 3; ++i) ids.push_back(submitLto(api, track, 800));
  waitForFirstIteration(api.port(), ids.front());

  postgres_->stop();
  auto client = makeClient(api.port());
  const auto down = client->Get("/healthz");
  ASSERT_TRUE(down);
  EXPECT_EQ(down->status, 503);
  EXPECT_EQ(bodyJson(down)["type"], "/problems/database_unavailable");
  std::this_thread::sleep_for(std::chrono::seconds(2));
  postgres_->start();

  const auto up = client->Get("/healthz");
  ASSERT_TRUE(up && up->status == 200) << describe(up);
  for (const std::int64_t id : ids) {
    const json done = waitForTerminal(*client, id);
    EXPECT_EQ(done["state"], "succeeded") << done.dump();
    const SseStream events = readEvents(api.port(), id);
    int finals = 0;
    for (const std::string& k : kinds(events)) finals += k == "succeeded" || k == "failed";
    EXPECT_EQ(finals, 1) << "job " << id << " finished " << finals << " times";
    std::cerr << "job " << id << ": " << done["attempts"] << " attempt(s)\n";
  }
  EXPECT_EQ(listItems(*client, "/v1/jobs?state=succeeded").size(), ids.size());
}

TEST_F(NodeFaultsTest, ApiNodeKilledUnderOpenStreamsClientsResumeOnAnother) {
  ServerProcess& api_1 = startNode("api", "api-1", 10);
  ServerProcess& api_2 = startNode("api", "api-2", 10);
  startNode("worker", "worker-a", 10);
  const std::int64_t track = uploadFsgVia(api_1);
  const std::int64_t id = submitLto(api_1, track, 800);

  std::vector<SseEvent> seen;
  const SseStream cut = readEvents(
      api_1.port(), id, {},
      [&](const SseEvent& e) {
        seen.push_back(e);
        if (seen.size() == 5) api_1.kill9();  // mid-stream, with the job still running
        return true;
      },
      true);
  ASSERT_GE(seen.size(), 5u);
  EXPECT_FALSE(cut.ended_by_server);
  const std::int64_t last = *seen.back().id;

  const SseStream rest = readEvents(api_2.port(), id, last);
  EXPECT_TRUE(rest.ended_by_server);
  ASSERT_FALSE(rest.events.empty());
  std::int64_t expected = last + 1;
  for (const SseEvent& e : rest.events) EXPECT_EQ(*e.id, expected++) << "gap or repeat";
  EXPECT_EQ(rest.events.back().event, "succeeded");
  // Both halves together are exactly the job's whole stream.
  EXPECT_EQ(static_cast<std::size_t>(rest.events.back().id.value()),
            readEvents(api_2.port(), id).events.size());
}

}  // namespace
}  // namespace pitwall::testing
