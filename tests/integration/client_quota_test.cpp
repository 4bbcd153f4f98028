// Issue 28 #5, #8: what one client (a token, or an address without tokens) may hold at once:
// queued jobs, stored bytes, open event streams, each 429 quota_exceeded with Retry-After past
// its limit while other clients are served; identical uploads stored once; streams that end
// after --max-stream-s. Before the change (1f7c970): 5000 maximal jobs were accepted in 6 s, 20
// uploads of one 16 MB file added 353 MB to the database, one client holding 32 streams made the
// 33rd from anyone a 503, and a stream on a job that never ran stayed open for ever.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "storage/sqlite_database.hpp"
#include "tests/integration/server_fixture.hpp"
#include "tests/integration/track_csv.hpp"

namespace pitwall::testing {
namespace {

const httplib::Headers kAlpha = {{"Authorization", "Bearer alpha"}};
const httplib::Headers kBeta = {{"Authorization", "Bearer beta"}};

class ClientQuotaTest : public ServerTest {
 protected:
  void startWithTokens(std::vector<std::string> args) {
    start(std::move(args), {{"PITWALL_TOKENS", "alpha,beta"}});
  }
  std::int64_t uploadAs(const httplib::Headers& who, const std::string& content,
                        int expected_status = 201) {
    const auto r = client().Post("/v1/tracks?filename=t.csv", who, content, "text/csv");
    EXPECT_TRUE(r && r->status == expected_status) << describe(r);
    return r && r->status == expected_status ? bodyJson(r)["id"].get<std::int64_t>() : 0;
  }
  httplib::Result job(const httplib::Headers& who, std::int64_t track, int nodes,
                      const std::string& key = "") {
    httplib::Headers headers = who;
    if (!key.empty()) headers.emplace("Idempotency-Key", key);
    return client().Post(
        "/v1/jobs", headers,
        json{{"type", "lto"}, {"track_id", track}, {"options", {{"nodes", nodes}}}}.dump(),
        "application/json");
  }
  void expectQuota(const httplib::Result& r, const std::string& quota, int limit) {
    ASSERT_TRUE(isProblem(r, 429, "quota_exceeded")) << describe(r);
    EXPECT_EQ(bodyJson(r)["quota"], quota);
    EXPECT_EQ(bodyJson(r)["limit"], limit);
    EXPECT_FALSE(r->get_header_value("Retry-After").empty());
  }
};

TEST_F(ClientQuotaTest, QueuedJobsPerClient) {
  startWithTokens({"--workers", "1", "--max-queued-jobs", "3"});
  const std::int64_t fsg = uploadAs(kAlpha, readFsg());
  const auto first = job(kAlpha, fsg, 6000);
  ASSERT_TRUE(first && first->status == 202) << describe(first);
  const std::int64_t running = bodyJson(first)["id"].get<std::int64_t>();
  waitForJob(client(), running, [](const json& j) { return j.value("state", "") == "running"; });
  for (int i = 0; i < 3; ++i) {
    const auto r = job(kAlpha, fsg, 300, "k" + std::to_string(i));
    ASSERT_TRUE(r && r->status == 202) << describe(r);
  }
  expectQuota(job(kAlpha, fsg, 300), "queued_jobs", 3);
  // A replay of a queued job is no new job; another client has its own quota.
  const auto replay = job(kAlpha, fsg, 300, "k0");
  EXPECT_TRUE(replay && replay->status == 200) << describe(replay);
  const auto other = job(kBeta, fsg, 300);
  EXPECT_TRUE(other && other->status == 202) << describe(other);
  EXPECT_EQ(listItems(client(), "/v1/jobs?state=queued").size(), 4u);
  expectAliveWithin(150);
  for (const json& j : listItems(client(), "/v1/jobs")) {
    client().Post("/v1/jobs/" + std::to_string(j["id"].get<int>()) + "/cancel", kAlpha, "", "");
  }
}

TEST_F(ClientQuotaTest, IdenticalUploadsAreStoredOnce) {
  startWithTokens({});
  // A valid circle padded with comments to 16 MB, the finding's file.
  std::string big = circleCsv();
  const std::string comment = "# " + std::string(998, 'p') + "\n";
  while (big.size() + comment.size() < 16000000) big += comment;
  const std::int64_t id = uploadAs(kAlpha, big);
  ASSERT_GT(id, 0);
  for (int i = 0; i < 19; ++i) EXPECT_EQ(uploadAs(i % 2 ? kAlpha : kBeta, big, 200), id);
  // Saved on Windows, with a trailing newline: the same canonical bytes, the same track.
  std::string crlf;
  for (const char c : circleCsv()) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const std::int64_t circle = uploadAs(kAlpha, circleCsv());
  EXPECT_EQ(uploadAs(kBeta, crlf + "\r\n\r\n", 200), circle);
  EXPECT_NE(uploadAs(kAlpha, circleCsv() + "# another lap\n"), circle);
  storage::SqliteDatabase db(server().dbPath());
  storage::Statement st = db.prepare("SELECT count(*), sum(length(source)) FROM tracks");
  ASSERT_TRUE(st.step());
  EXPECT_EQ(st.columnInt(0), 3);
  EXPECT_LT(st.columnInt(1), 16100000);
  // One upload's body and its hash at a time, not twenty parses and copies.
  expectAliveWithin(250);
}

TEST_F(ClientQuotaTest, StoredBytesPerClient) {
  startWithTokens({"--max-stored-mb", "1"});
  std::string padded = circleCsv();
  const std::string comment = "# " + std::string(998, 'p') + "\n";
  while (padded.size() < 800000) padded += comment;
  const std::int64_t first = uploadAs(kAlpha, padded);
  ASSERT_GT(first, 0);
  const auto more =
      client().Post("/v1/tracks?filename=t.csv", kAlpha, padded + comment, "text/csv");
  expectQuota(more, "stored_bytes", 1 << 20);
  EXPECT_NE(bodyJson(more)["detail"].get<std::string>().find("--max-stored-mb"), std::string::npos);
  // What is stored already costs nothing again; another client has its own megabyte.
  EXPECT_EQ(uploadAs(kAlpha, padded, 200), first);
  EXPECT_GT(uploadAs(kBeta, padded + comment), 0);
  // Regression runs count too: 100 cases of 2.3 KB do not fit the 200 KB left.
  json cases = json::array();
  for (int i = 0; i < 100; ++i) {
    cases.push_back(
        {{"case", std::to_string(i) + std::string(290, 'c')}, {"error", std::string(2000, 'e')}});
  }
  expectQuota(client().Post("/v1/regress-runs", kAlpha,
                            json{{"suite", "s"}, {"passed", true}, {"results", cases}}.dump(),
                            "application/json"),
              "stored_bytes", 1 << 20);
}

TEST_F(ClientQuotaTest, EventStreamsPerClientAndEndedAfterTheirMaximumDuration) {
  startWithTokens({"--workers", "1", "--max-client-streams", "2", "--max-stream-s", "3"});
  const std::int64_t fsg = uploadAs(kAlpha, readFsg());
  const auto busy = job(kAlpha, fsg, 8000);
  ASSERT_TRUE(busy && busy->status == 202) << describe(busy);
  waitForJob(client(), bodyJson(busy)["id"].get<std::int64_t>(),
             [](const json& j) { return j.value("state", "") == "running"; });
  const auto waiting = job(kAlpha, fsg, 300);  // queued behind it: its stream only waits
  ASSERT_TRUE(waiting && waiting->status == 202) << describe(waiting);
  const std::int64_t id = bodyJson(waiting)["id"].get<std::int64_t>();

  std::atomic<int> open{0};
  std::vector<SseStream> held(2);
  std::vector<std::thread> holders;
  for (int i = 0; i < 2; ++i) {
    holders.emplace_back([&, i] {
      held[static_cast<std::size_t>(i)] = readEvents(
          port(), id, std::nullopt,
          [&](const SseEvent&) {
            ++open;
            return true;
          },
          false, kAlpha);
    });
  }
  while (open < 2) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const std::string path = "/v1/jobs/" + std::to_string(id) + "/events";
  expectQuota(client().Get(path, kAlpha), "event_streams", 2);
  // Another client's stream is served.
  const SseStream beta = readEvents(
      port(), id, std::nullopt, [](const SseEvent&) { return false; }, false, kBeta);
  EXPECT_EQ(beta.status, 200);
  expectAliveWithin(150);
  for (auto& t : holders) t.join();
  // The server ended both after 3 s, with no final event: the job is still queued.
  for (const SseStream& s : held) {
    EXPECT_TRUE(s.ended_by_server);
    ASSERT_EQ(s.events.size(), 1u);
    EXPECT_EQ(s.events[0].event, "queued");
  }
  // And the client resumes where it was: the next event after 1 is the cancel.
  client().Post("/v1/jobs/" + std::to_string(id) + "/cancel", kAlpha, "", "");
  const SseStream resumed = readEvents(
      port(), id, 1, [](const SseEvent&) { return false; }, false, kAlpha);
  ASSERT_EQ(resumed.events.size(), 1u);
  EXPECT_EQ(resumed.events[0].id, 2);
  EXPECT_EQ(resumed.events[0].event, "cancelled");
  client().Post("/v1/jobs/" + std::to_string(bodyJson(busy)["id"].get<int>()) + "/cancel", kAlpha,
                "", "");
}

}  // namespace
}  // namespace pitwall::testing
