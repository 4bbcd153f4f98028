// Issue 28 #1, #2, #6: every request is bounded in memory before its work starts. A JSON body
// is refused by its element count before anything is built, a regression run by its number of
// cases, a stored row is never larger than its request, listings page by bytes instead of
// parsing whole rows, and reads of a track leave its 16 MB source in the database. Each test
// asserts the answer, the server's survival and its peak memory (VmHWM). Before the change
// (1f7c970): 16 MB of {} peaked at 664 MB and six at once ended the server; a 1 MB regression
// run became a 12.5 MB row (289 MB peak) and listing it took 205 MB; 16 GETs of a 16 MB track's
// deployment added 435 MB.
#include <gtest/gtest.h>

#include <atomic>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "storage/sqlite_database.hpp"
#include "tests/integration/memory_bounds.hpp"
#include "tests/integration/server_fixture.hpp"
#include "tests/integration/track_csv.hpp"

namespace pitwall::testing {
namespace {

// {"type":"lto","options":[{},{},…]} with `objects` empty objects: 5 elements before them
// (the outer object, three strings, the bracket at column 25), then one every 3 bytes.
std::string emptyObjectsBody(std::size_t objects) {
  std::string body = "{\"type\":\"lto\",\"options\":[";
  body.reserve(body.size() + 3 * objects + 2);
  for (std::size_t i = 0; i + 1 < objects; ++i) body += "{},";
  body += "{}]}";
  return body;
}

// A regression run of `cases` results, each `{"case":"c<i>"}` plus `extra` members.
std::string regressRunBody(int cases, const std::string& extra = "") {
  std::string body = "{\"suite\":\"s\",\"passed\":true,\"results\":[";
  for (int i = 0; i < cases; ++i) {
    if (i > 0) body += ",";
    body += "{\"case\":\"c" + std::to_string(i) + "\"" + extra + "}";
  }
  return body + "]}";
}

class RequestMemoryTest : public ServerTest {
 protected:
  void SetUp() override { start(); }

  // POSTs `count` copies of `body` at once, each on its own connection; the answers.
  std::vector<httplib::Result> postAtOnce(int count, const std::string& path,
                                          const std::string& body) {
    std::vector<std::optional<httplib::Result>> results(static_cast<std::size_t>(count));
    std::vector<std::thread> threads;
    for (int i = 0; i < count; ++i) {
      threads.emplace_back([&, i] {
        auto c = makeClient(port());
        results[static_cast<std::size_t>(i)].emplace(c->Post(path, body, "application/json"));
      });
    }
    for (auto& t : threads) t.join();
    std::vector<httplib::Result> out;
    for (auto& r : results) out.push_back(std::move(*r));
    return out;
  }
};

TEST_F(RequestMemoryTest, SixteenMegabytesOfEmptyObjectsAre413BeforeAnythingIsBuilt) {
  const std::string body = emptyObjectsBody(5300000);  // 15.9 MB
  for (const httplib::Result& r : postAtOnce(6, "/v1/jobs", body)) {
    ASSERT_TRUE(isProblem(r, 413, "json_too_large")) << describe(r);
    const json p = bodyJson(r);
    EXPECT_EQ(p["max_elements"], 50000);
    EXPECT_EQ(p["line"], 1);
    // Element 50 001 is the 49 996th object.
    EXPECT_EQ(p["column"], 26 + 3 * (49996 - 1)) << p;
    EXPECT_NE(p["detail"].get<std::string>().find("50000"), std::string::npos) << p;
  }
  // Six bodies of 16 MB in memory at once, not six DOMs of 8 million objects (664 MB each).
  expectAliveWithin(250);
}

TEST_F(RequestMemoryTest, ABodyUnderTheElementCapIsValidatedAsUsual) {
  // 50 000 elements: within the cap, so the usual field error names the culprit.
  const auto r = client().Post("/v1/jobs", emptyObjectsBody(50000 - 5), "application/json");
  EXPECT_TRUE(isProblem(r, 400, "invalid_field")) << describe(r);
  EXPECT_EQ(bodyJson(r)["field"], "options");
  // Vehicles and deployments take the same bound.
  std::string vehicle = "{\"mass_kg\":[";
  for (int i = 0; i < 60000; ++i) vehicle += "1,";
  vehicle += "1]}";
  EXPECT_TRUE(
      isProblem(client().Post("/v1/vehicles", vehicle, "application/json"), 413, "json_too_large"));
  expectAliveWithin(300);
}

TEST_F(RequestMemoryTest, ARegressionRunIsCappedAndStoredNoLargerThanItsRequest) {
  // The finding's 1 MB of bare cases (78 000 of them): refused by the element count.
  std::string flood = "{\"suite\":\"s\",\"passed\":true,\"results\":[";
  while (flood.size() < 1000000) flood += "{\"case\":\"a\"},";
  flood += "{\"case\":\"a\"}]}";
  EXPECT_TRUE(isProblem(client().Post("/v1/regress-runs", flood, "application/json"), 413,
                        "json_too_large"));
  // 1001 cases pass the element count but not the case cap.
  const auto over = client().Post("/v1/regress-runs", regressRunBody(1001), "application/json");
  ASSERT_TRUE(isProblem(over, 413, "too_many_items")) << describe(over);
  EXPECT_EQ(bodyJson(over)["max_items"], 1000);
  EXPECT_EQ(bodyJson(over)["field"], "results");

  // 1000 bare cases are stored as they came: one key each, no nulls added.
  const std::string body = regressRunBody(1000);
  const auto stored = client().Post("/v1/regress-runs", body, "application/json");
  ASSERT_TRUE(stored && stored->status == 201) << describe(stored);
  const json listed = listItems(client(), "/v1/regress-runs?suite=s");
  ASSERT_EQ(listed.size(), 1u);
  ASSERT_EQ(listed[0]["results"].size(), 1000u);
  EXPECT_EQ(listed[0]["results"][999], json({{"case", "c999"}}));
  {
    storage::SqliteDatabase db(server().dbPath());
    storage::Statement st = db.prepare("SELECT length(results) FROM regress_runs");
    ASSERT_TRUE(st.step());
    EXPECT_LE(st.columnInt(0), static_cast<std::int64_t>(body.size()));
  }
  expectAliveWithin(300);
}

TEST_F(RequestMemoryTest, ListingRegressionRunsPagesByBytesAndNeverParsesRows) {
  // Six runs of 1000 cases with the longest error allowed: about 2.1 MB stored each.
  const std::string error = ",\"error\":\"" + std::string(2000, 'e') + "\"";
  const std::string body = regressRunBody(1000, error);
  for (int i = 0; i < 6; ++i) {
    const auto r = client().Post("/v1/regress-runs", body, "application/json");
    ASSERT_TRUE(r && r->status == 201) << describe(r);
  }
  {
    // A row from before the caps: 12 MB of results, as a 1 MB request used to become.
    storage::SqliteDatabase db(server().dbPath());
    db.execute(
        "INSERT INTO regress_runs (suite, solver_version, passed, results, created_at, "
        "stored_bytes) VALUES ('s', 'old', 1, '[' || replace(hex(zeroblob(6000000)), "
        "'0', ' ') || ']', '2026-01-01T00:00:00.000Z', 12000002)");
  }
  const double before = processMemory(server().pid()).peak_mib;
  std::vector<std::int64_t> seen;
  std::string path = "/v1/regress-runs?suite=s&limit=50";
  int pages = 0;
  for (;;) {
    const auto r = client().Get(path);
    ASSERT_TRUE(r && r->status == 200) << describe(r);
    EXPECT_LT(r->body.size(), 9u << 20) << "a page is bounded by bytes";
    const json page = bodyJson(r);
    ++pages;
    for (const json& run : page["items"]) {
      seen.push_back(run["id"].get<std::int64_t>());
      if (run["solver_version"] == "old") {
        EXPECT_TRUE(run["results_omitted"].get<bool>()) << "12 MB is over a page";
        EXPECT_TRUE(run["results"].is_null());
      } else {
        EXPECT_FALSE(run["results_omitted"].get<bool>());
        EXPECT_EQ(run["results"].size(), 1000u);
      }
    }
    if (page["next_cursor"].is_null()) break;
    path = "/v1/regress-runs?suite=s&limit=50&cursor=" + page["next_cursor"].get<std::string>();
  }
  EXPECT_EQ(seen, (std::vector<std::int64_t>{7, 6, 5, 4, 3, 2, 1}));
  EXPECT_GE(pages, 2);
  // Eight listings at once: the page's bytes each, no DOM of a row.
  std::vector<std::thread> threads;
  std::atomic<int> ok{0};
  for (int i = 0; i < 8; ++i) {
    threads.emplace_back([&] {
      auto c = makeClient(port());
      const auto r = c->Get("/v1/regress-runs?suite=s&limit=50");
      if (r && r->status == 200) ++ok;
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok, 8);
  const double after = processMemory(server().pid()).peak_mib;
  EXPECT_LT(after - before, 200 + kSanitizerSlackMib)
      << "VmHWM " << before << " -> " << after << " MiB";
  expectAliveWithin(300);
}

TEST_F(RequestMemoryTest, ReadsOfATrackLeaveItsSourceInTheDatabase) {
  // A valid circle padded with comment lines to 16 MB: the largest source an upload can hold.
  std::string csv = circleCsv();
  const std::string comment = "# " + std::string(998, 'p') + "\n";
  while (csv.size() + comment.size() < 16000000) csv += comment;
  const auto up = client().Post("/v1/tracks?filename=big.csv", csv, "text/csv");
  ASSERT_TRUE(up && up->status == 201) << describe(up);
  const std::string id = std::to_string(bodyJson(up)["id"].get<std::int64_t>());
  const double before = processMemory(server().pid()).peak_mib;
  std::vector<std::thread> threads;
  std::atomic<int> answered{0};
  for (int i = 0; i < 16; ++i) {
    threads.emplace_back([&, i] {
      auto c = makeClient(port());
      const auto status = [](const httplib::Result& r) { return r ? r->status : 0; };
      switch (i % 4) {
        case 0:
          if (status(c->Get("/v1/tracks/" + id + "/deployment")) == 200) ++answered;
          break;
        case 1:
          if (status(c->Get("/v1/tracks/" + id)) == 200) ++answered;
          break;
        case 2:  // nothing solved yet
          if (status(c->Get("/v1/tracks/" + id + "/raceline")) == 404) ++answered;
          break;
        default:  // vehicle 99 is looked up after the track was found
          if (status(c->Post(
                  "/v1/jobs",
                  json{{"type", "lto"}, {"track_id", std::stoll(id)}, {"vehicle_id", 99}}.dump(),
                  "application/json")) == 422) {
            ++answered;
          }
          break;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(answered, 16);
  const double after = processMemory(server().pid()).peak_mib;
  EXPECT_LT(after - before, 40 + kSanitizerSlackMib)
      << "VmHWM " << before << " -> " << after << " MiB";
  expectAliveWithin(300);
}

}  // namespace
}  // namespace pitwall::testing
