// Issue 28 #5, the load test of the quotas: one client floods the queue, another submits one
// job, and that job starts next, not after the flood. The queue serves the client served least
// recently (round robin); before the change (1f7c970) it was FIFO and the second client waited
// behind every job of the first. Clients are tokens here, and addresses without tokens.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "tests/integration/raw_connection.hpp"
#include "tests/integration/server_fixture.hpp"

namespace pitwall::testing {
namespace {

constexpr int kFlood = 30;

class FairQueueTest : public ServerTest {
 protected:
  // Every job's start, from the job list, in the order they started.
  std::vector<std::pair<std::string, std::int64_t>> startOrder() {
    std::vector<std::pair<std::string, std::int64_t>> started;
    for (const json& j : listItems(client(), "/v1/jobs?limit=200")) {
      if (j["started_at"].is_string()) {
        started.emplace_back(j["started_at"].get<std::string>(), j["id"].get<std::int64_t>());
      }
    }
    std::sort(started.begin(), started.end());
    return started;
  }

  // How many of `flood` started after `submitted_at` and before `job` did.
  int floodJobsStartedAhead(const std::vector<std::int64_t>& flood, std::int64_t job,
                            const std::vector<std::int64_t>& started_at_submit) {
    int ahead = 0;
    for (const auto& [at, id] : startOrder()) {
      if (id == job) break;
      const bool was_started = std::find(started_at_submit.begin(), started_at_submit.end(), id) !=
                               started_at_submit.end();
      if (!was_started && std::find(flood.begin(), flood.end(), id) != flood.end()) ++ahead;
    }
    return ahead;
  }

  std::vector<std::int64_t> notQueued() {
    std::vector<std::int64_t> ids;
    for (const json& j : listItems(client(), "/v1/jobs?limit=200")) {
      if (j["state"] != "queued") ids.push_back(j["id"].get<std::int64_t>());
    }
    return ids;
  }

  void cancelAll() {
    for (const json& j : listItems(client(), "/v1/jobs?limit=200&state=queued")) {
      client().Post("/v1/jobs/" + std::to_string(j["id"].get<int>()) + "/cancel",
                    {{"Authorization", "Bearer flood"}}, "", "");
    }
  }
};

TEST_F(FairQueueTest, AFloodingTokenDoesNotHoldBackAnotherTokensJob) {
  start({"--workers", "1"}, {{"PITWALL_TOKENS", "flood,single"}});
  const httplib::Headers flood_auth = {{"Authorization", "Bearer flood"}};
  const auto track =
      client().Post("/v1/tracks?filename=FSG.yaml", flood_auth, readFsg(), "application/x-yaml");
  ASSERT_TRUE(track && track->status == 201) << describe(track);
  const json body = {
      {"type", "lto"}, {"track_id", bodyJson(track)["id"]}, {"options", {{"nodes", 800}}}};
  std::vector<std::int64_t> flood;
  for (int i = 0; i < kFlood; ++i) {
    const auto r = client().Post("/v1/jobs", flood_auth, body.dump(), "application/json");
    ASSERT_TRUE(r && r->status == 202) << describe(r);
    flood.push_back(bodyJson(r)["id"].get<std::int64_t>());
  }
  waitForJob(client(), flood[0], [](const json& j) { return j.value("state", "") != "queued"; });
  const std::vector<std::int64_t> started_at_submit = notQueued();
  const auto submitted = std::chrono::steady_clock::now();
  const auto r = client().Post("/v1/jobs", {{"Authorization", "Bearer single"}}, body.dump(),
                               "application/json");
  ASSERT_TRUE(r && r->status == 202) << describe(r);
  const std::int64_t single = bodyJson(r)["id"].get<std::int64_t>();
  const json started =
      waitForJob(client(), single, [](const json& j) { return j.value("state", "") != "queued"; });
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - submitted).count();
  RecordProperty("single_job_wait_s", std::to_string(waited));
  std::cout << "the single job started " << waited << " s after it was submitted\n";
  // At most the flood job being claimed as it arrived went first; FIFO had all of them.
  EXPECT_LE(floodJobsStartedAhead(flood, single, started_at_submit), 1);
  EXPECT_GE(listItems(client(), "/v1/jobs?state=queued&limit=200").size(),
            static_cast<std::size_t>(kFlood - 5))
      << "the flood was still queued when the single job started";
  expectAliveWithin(150);
  cancelAll();
}

TEST_F(FairQueueTest, WithoutTokensEachAddressIsAClient) {
  start({"--workers", "1", "--max-queued-jobs", "5"});
  const json fsg = uploadFsg(client());
  const std::string body =
      json{{"type", "lto"}, {"track_id", fsg["id"]}, {"options", {{"nodes", 800}}}}.dump();
  std::vector<std::int64_t> flood;
  for (int i = 0; i < 6; ++i) {
    const auto r = client().Post("/v1/jobs", body, "application/json");
    ASSERT_TRUE(r && r->status == 202) << describe(r);
    flood.push_back(bodyJson(r)["id"].get<std::int64_t>());
    if (i == 0) {
      waitForJob(client(), flood[0],
                 [](const json& j) { return j.value("state", "") != "queued"; });
    }
  }
  // 127.0.0.1 has 5 queued, its quota; 127.0.0.2 is another client.
  const auto over = client().Post("/v1/jobs", body, "application/json");
  EXPECT_TRUE(isProblem(over, 429, "quota_exceeded")) << describe(over);
  const std::vector<std::int64_t> started_at_submit = notQueued();
  RawConnection other(port(), "127.0.0.2");
  other.send("POST /v1/jobs HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port()) +
             "\r\nContent-Type: application/json\r\nContent-Length: " +
             std::to_string(body.size()) + "\r\n\r\n" + body);
  const auto [status, answer] = other.response();
  ASSERT_EQ(status, 202) << answer;
  const std::int64_t single = json::parse(answer)["id"].get<std::int64_t>();
  waitForJob(client(), single, [](const json& j) { return j.value("state", "") != "queued"; });
  EXPECT_LE(floodJobsStartedAhead(flood, single, started_at_submit), 1);
  cancelAll();
}

}  // namespace
}  // namespace pitwall::testing
