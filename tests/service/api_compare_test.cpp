// GET /v1/compare on stored race lines: the numbers of two constant-speed laps, and a named
// problem for every pair that cannot be compared.
#include "api/compare_handlers.hpp"
#include "api/job_handlers.hpp"
#include "api/result_handlers.hpp"
#include "storage/job_store.hpp"
#include "storage/track_store.hpp"
#include "tests/service/api_test_fixture.hpp"
#include "tests/service/race_line_json.hpp"

namespace pitwall::testing {
namespace {

using nlohmann::json;

class ApiCompareTest : public ApiTest {
 protected:
  double lengthOf(std::int64_t track) {
    const auto record = storage::TrackStore(ctx_.db()).find(track);
    return json::parse(record->facts).at("length_m").get<double>();
  }
  std::int64_t submit(const json& body) {
    return json::parse(api::createJob(ctx_, jsonRequest(body)).body).at("id").get<std::int64_t>();
  }
  // Queues an LTO job on `track` and finishes it with a constant-speed race line.
  std::int64_t solvedLto(std::int64_t track, double speed) {
    const std::int64_t id = submit({{"type", "lto"}, {"track_id", track}});
    storage::JobStore jobs(ctx_.db());
    const auto claimed = jobs.claimNext();
    EXPECT_EQ(claimed->id, id);
    storage::JobOutcome outcome;
    outcome.state = storage::JobState::Succeeded;
    outcome.result = json{{"lap_time_s", lengthOf(track) / speed}, {"scheme", "euler"}}.dump();
    const std::string line = constantSpeedRaceLineJson(lengthOf(track), speed);
    outcome.files.push_back({api::kRaceLineJsonFile, "application/json", line, "hash"});
    EXPECT_TRUE(jobs.finish(claimed->id, claimed->attempts, outcome));
    return id;
  }
  api::ApiRequest compare(const std::string& a, const std::string& b) {
    api::ApiRequest r;
    r.method = "GET";
    if (!a.empty()) r.query["a"] = a;
    if (!b.empty()) r.query["b"] = b;
    return r;
  }
};

TEST_F(ApiCompareTest, TwoConstantSpeedLapsGiveTheAnalyticDelta) {
  const std::int64_t track = uploadFsg();
  const double length = lengthOf(track);
  const std::int64_t a = solvedLto(track, 10.0);
  const std::int64_t b = solvedLto(track, 12.0);
  api::ApiRequest request = compare(std::to_string(a), std::to_string(b));
  request.query["sectors"] = "10";
  const json c = json::parse(api::compareJobs(ctx_, request).body);
  EXPECT_DOUBLE_EQ(c.at("a").at("lap_time_s"), length / 10.0);
  EXPECT_DOUBLE_EQ(c.at("b").at("lap_time_s"), length / 12.0);
  EXPECT_EQ(c.at("a").at("job_id"), a);
  EXPECT_EQ(c.at("a").at("scheme"), "euler");
  EXPECT_NEAR(c.at("delta_s").get<double>(), -length / 60.0, 1e-9);
  EXPECT_EQ(c.at("faster"), "b");
  const json& samples = c.at("samples");
  ASSERT_EQ(samples.at("s_m").size(), 500u);
  for (std::size_t k = 0; k < 500; ++k) {
    const double s = samples.at("s_m")[k].get<double>();
    // t_b - t_a = s/12 - s/10 = -s/60
    EXPECT_NEAR(samples.at("delta_t_s")[k].get<double>(), -s / 60.0, 1e-9) << "at s = " << s;
    EXPECT_NEAR(samples.at("vx_b_mps")[k].get<double>(), 12.0, 1e-12);
  }
  EXPECT_EQ(c.at("sectors").size(), 10u);
  EXPECT_EQ(c.at("sector_source"), "equal");
  EXPECT_EQ(c.at("largest_sectors").size(), 3u);
  // A tenth of the lap: length/100 s against length/120 s.
  EXPECT_NEAR(c.at("sectors")[4].at("delta_s").get<double>(), -length / 600.0, 1e-9);
  EXPECT_EQ(c.at("sectors")[4].at("number"), 5);
  EXPECT_EQ(c.at("sectors")[4].at("name"), "S5");
  EXPECT_EQ(c.at("track_id"), track);
  // No options and one car: nothing differs but the laps.
  EXPECT_TRUE(c.at("differences").empty()) << c.at("differences").dump();

  api::ApiRequest sectors = compare(std::to_string(a), std::to_string(b));
  sectors.query["sectors"] = "4";
  sectors.query["samples"] = "11";
  const json four = json::parse(api::compareJobs(ctx_, sectors).body);
  EXPECT_EQ(four.at("sectors").size(), 4u);
  EXPECT_EQ(four.at("samples").at("s_m").size(), 11u);
}

TEST_F(ApiCompareTest, PairsThatCannotBeComparedAreNamedProblems) {
  const std::int64_t track = uploadFsg();
  const std::int64_t a = solvedLto(track, 10.0);
  const std::int64_t other_track = uploadFsg(1);
  const std::int64_t elsewhere = solvedLto(other_track, 10.0);
  const std::int64_t sim = submit({{"type", "sim"}, {"lto_job_id", a}});
  const std::int64_t queued = submit({{"type", "lto"}, {"track_id", track}});
  const std::string A = std::to_string(a);

  json p = problemOf([&] { api::compareJobs(ctx_, compare(A, "")); }, 400);
  EXPECT_EQ(p.at("parameter"), "b");
  p = problemOf([&] { api::compareJobs(ctx_, compare("x1", A)); }, 400);
  EXPECT_EQ(p.at("parameter"), "a");
  p = problemOf([&] { api::compareJobs(ctx_, compare(A, "999")); }, 404);
  EXPECT_EQ(p.at("parameter"), "b");
  // A sim compares once it has finished and stored its log.
  p = problemOf([&] { api::compareJobs(ctx_, compare(A, std::to_string(sim))); }, 409);
  EXPECT_EQ(p.at("type"), "/problems/job_not_finished");
  EXPECT_EQ(p.at("parameter"), "b");
  p = problemOf([&] { api::compareJobs(ctx_, compare(std::to_string(queued), A)); }, 409);
  EXPECT_EQ(p.at("type"), "/problems/lto_not_succeeded");
  EXPECT_EQ(p.at("state"), "queued");
  EXPECT_EQ(p.at("parameter"), "a");
  p = problemOf([&] { api::compareJobs(ctx_, compare(A, std::to_string(elsewhere))); }, 422);
  EXPECT_EQ(p.at("type"), "/problems/different_tracks");
  EXPECT_NE(p.at("detail").get<std::string>().find("one track"), std::string::npos);
  api::ApiRequest bad = compare(A, A);
  bad.query["sectors"] = "2";
  p = problemOf([&] { api::compareJobs(ctx_, bad); }, 400);
  EXPECT_EQ(p.at("parameter"), "sectors");
  bad.query.erase("sectors");
  bad.query["samples"] = "100000";
  p = problemOf([&] { api::compareJobs(ctx_, bad); }, 400);
  EXPECT_EQ(p.at("parameter"), "samples");
}

TEST_F(ApiCompareTest, JobOptionDefaultsAreWhatAJobWithoutOptionsStores) {
  const std::int64_t track = uploadFsg();
  const json defaults = json::parse(api::jobOptionDefaults(ctx_, api::ApiRequest{}).body);
  const json job =
      json::parse(api::createJob(ctx_, jsonRequest({{"type", "lto"}, {"track_id", track}})).body);
  EXPECT_EQ(defaults.at("lto"), job.at("options"));
  EXPECT_EQ(defaults.at("sim").at("horizon"), 40);
  EXPECT_EQ(defaults.at("sim").at("plant"), "full");
}

}  // namespace
}  // namespace pitwall::testing
