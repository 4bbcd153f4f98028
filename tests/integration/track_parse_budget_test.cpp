// Issue 14 #3, defence in depth: uploads are parsed and smoothed in a child process under a
// time and a memory budget (--parse-time-limit, --parse-memory-mb). A track that is legal by
// every size limit but costs more than the budget gets a 422 naming the limit; the server
// stays healthy, stores nothing, and the next upload works.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "api/problem.hpp"
#include "api/track_summary.hpp"
#include "tests/integration/raw_connection.hpp"
#include "tests/integration/server_fixture.hpp"
#include "tests/integration/track_csv.hpp"

namespace pitwall::testing {
namespace {

// 99 000 points (the limit is 100 000) on a 4 km circle: legal, and about 1 s and 80 MB to
// smooth in a Release build here (2026-12-21), far more under the sanitizers.
std::string costlyCircleCsv() {
  const int n = 99000;
  return centerlineCsv(n, [n](int i, double& x, double& y) {
    const double a = 2 * kPi * i / n;
    x = 4000 * std::cos(a);
    y = 4000 * std::sin(a);
  });
}

class TrackParseBudgetTest : public ServerTest {
 protected:
  // The costly upload: a 422 parse_budget_exceeded naming `limit`, nothing stored, the server
  // healthy and able to take an ordinary track right after.
  json exceeded(const std::string& limit) {
    const auto r = client().Post("/v1/tracks?filename=costly.csv", costlyCircleCsv(), "text/csv");
    EXPECT_TRUE(isProblem(r, 422, "parse_budget_exceeded")) << describe(r);
    const json problem = r ? json::parse(r->body, nullptr, false) : json();
    EXPECT_EQ(problem.value("limit", ""), limit) << problem;
    const auto health = client().Get("/healthz");
    EXPECT_TRUE(health && health->status == 200) << describe(health);
    EXPECT_TRUE(listItems(client(), "/v1/tracks").empty());
    const auto next = client().Post("/v1/tracks?filename=circle.csv", circleCsv(), "text/csv");
    EXPECT_TRUE(next && next->status == 201) << describe(next);
    EXPECT_EQ(listItems(client(), "/v1/tracks").size(), 1u);
    return problem;
  }
};

TEST_F(TrackParseBudgetTest, ATrackOverTheTimeLimitIsA422NamingTheLimitAndIsKilledInTime) {
  // 0.3 s, not 1 s: the costly circle took 0.99-1.1 s, and on a quiet machine it sometimes
  // finished inside a 1 s budget (a 201 instead of the 422).
  start({"--parse-time-limit", "0.3"});
  const auto t0 = std::chrono::steady_clock::now();
  const json problem = exceeded("time");
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(problem.value("limit_s", 0.0), 0.3) << problem;
  const std::string detail = problem.value("detail", "");
  EXPECT_NE(detail.find("more than 0.3 s"), std::string::npos) << detail;
  EXPECT_NE(detail.find("--parse-time-limit"), std::string::npos) << detail;
  EXPECT_NE(detail.find("resample"), std::string::npos) << detail;
  // The parser was stopped at the limit, not left to finish (the 201 after it included).
  EXPECT_LT(elapsed_s, 6.0);
}

// Under ASan the parser's resident memory includes the shadow pages and the allocator's
// quarantine: an ordinary upload took 64-100 MiB there, the 99 000-point circle 400-800 MiB.
#if defined(__SANITIZE_ADDRESS__)
constexpr int kTightMemoryMib = 200;
#else
constexpr int kTightMemoryMib = 64;
#endif

TEST_F(TrackParseBudgetTest, ATrackOverTheMemoryLimitIsA422NamingTheLimit) {
  start({"--parse-memory-mb", std::to_string(kTightMemoryMib)});
  const json problem = exceeded("memory");
  EXPECT_EQ(problem.value("limit_mib", 0), kTightMemoryMib) << problem;
  const std::string detail = problem.value("detail", "");
  EXPECT_NE(detail.find("more than " + std::to_string(kTightMemoryMib) + " MiB"), std::string::npos)
      << detail;
  EXPECT_NE(detail.find("--parse-memory-mb"), std::string::npos) << detail;
}

// Issue 28 #4: the budget measures the parser alone. Before the change (1f7c970) the parent
// read the child's resident size before it had exec'd, when it still shared all of the
// server's pages: a server grown past the budget refused every upload, FSG included.
TEST_F(TrackParseBudgetTest, ALargeServerStillParsesAValidFileWithinTheBudget) {
  start({"--parse-memory-mb", std::to_string(kTightMemoryMib)});
  // The server grows by what clients send it: 16 uploads of 16 MB, stalled before their last
  // kilobyte, hold 256 MB of bodies in its memory.
  std::vector<std::unique_ptr<RawConnection>> stalled = stalledUploads(port(), 16);
  double resident = 0;
  for (int i = 0; i < 100 && resident < kTightMemoryMib + 100; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    resident = processMemory(server().pid()).resident_mib;
  }
  ASSERT_GT(resident, kTightMemoryMib + 100) << "the server did not grow past the budget";
  for (int i = 0; i < 3; ++i) {
    const auto r = client().Post("/v1/tracks?filename=FSG.yaml&name=FSG" + std::to_string(i),
                                 readFsg() + std::string(static_cast<std::size_t>(i), '\n') + "#",
                                 "application/x-yaml");
    EXPECT_TRUE(r && r->status == 201)
        << "with the server at " << resident << " MiB: " << describe(r);
  }
  stalled.clear();
  const auto health = client().Get("/healthz");
  EXPECT_TRUE(health && health->status == 200) << describe(health);
}

TEST_F(TrackParseBudgetTest, TheSameTrackWithinABudgetItFitsIsStored) {
  start({"--parse-time-limit", "120", "--parse-memory-mb", "2048"});  // room for the sanitizers
  const auto r = client().Post("/v1/tracks?filename=costly.csv", costlyCircleCsv(), "text/csv");
  ASSERT_TRUE(r && r->status == 201) << describe(r);
  const json facts = json::parse(r->body)["facts"];
  EXPECT_EQ(facts["points"], 99000);
  EXPECT_NEAR(facts["length_m"].get<double>(), 2 * kPi * 4000, 1.0);
}

TEST_F(TrackParseBudgetTest, TheParserProcessStoresWhatParsingInProcessGives) {
  start();
  const auto r = client().Post("/v1/tracks?filename=FSG.yaml", readFsg(), "application/x-yaml");
  ASSERT_TRUE(r && r->status == 201) << describe(r);
  const auto stored = client().Get("/v1/tracks/" + std::to_string(bodyJson(r)["id"].get<int>()));
  ASSERT_TRUE(stored && stored->status == 200) << describe(stored);
  const json track = bodyJson(stored);
  // The same code in this process: the child's answer survives the pipe exactly.
  const api::TrackSummary here = api::summarizeTrack(readFsg(), "FSG.yaml");
  EXPECT_EQ(track["format"], here.format);
  EXPECT_EQ(track["facts"], here.facts);
  EXPECT_EQ(track["geometry"], here.geometry);
}

TEST_F(TrackParseBudgetTest, ARejectedTrackIsNamedAsInProcessThroughTheParserProcess) {
  start();
  const auto r = client().Post("/v1/tracks?filename=arc.csv", openArcCsv(), "text/csv");
  EXPECT_TRUE(isProblem(r, 422, "track_rejected")) << describe(r);
  const json problem = r ? json::parse(r->body, nullptr, false) : json();
  try {
    (void)api::summarizeTrack(openArcCsv(), "arc.csv");
    ADD_FAILURE() << "the open arc was accepted in process";
  } catch (const api::ApiError& e) {
    EXPECT_EQ(problem.value("detail", ""), e.what());
    EXPECT_EQ(problem["code"], e.extra()["code"]) << problem;
  }
  EXPECT_TRUE(listItems(client(), "/v1/tracks").empty());
}

}  // namespace
}  // namespace pitwall::testing
