// The lap analysis (GET /v1/jobs/{id}/analysis, POST /v1/analysis) and GET /v1/compare of a
// driven lap against its plan, on stored results worked out by hand: an LTO line at a constant
// 10 m/s round FSG and a sim that drove it at 8 m/s, so every lap time, gap and sector delta is
// a length over a speed.
#include <sstream>

#include "api/analysis_handlers.hpp"
#include "api/compare_handlers.hpp"
#include "api/job_handlers.hpp"
#include "api/result_handlers.hpp"
#include "solver/sim/sim_report.hpp"
#include "storage/job_store.hpp"
#include "storage/track_store.hpp"
#include "tests/service/api_test_fixture.hpp"
#include "tests/service/race_line_json.hpp"

namespace pitwall::testing {
namespace {

using nlohmann::json;

constexpr double kPlanSpeed = 10.0;
constexpr double kDrivenSpeed = 8.0;
constexpr double kStep = 0.05;

class ApiAnalysisTest : public ApiTest {
 protected:
  void SetUp() override {
    track_ = uploadFsg();
    const auto record = storage::TrackStore(ctx_.db()).find(track_);
    length_ = json::parse(record->facts).at("length_m").get<double>();
  }
  std::int64_t submit(const json& body) {
    return json::parse(api::createJob(ctx_, jsonRequest(body)).body).at("id").get<std::int64_t>();
  }
  void finish(std::int64_t id, storage::JobState state, const json& result,
              std::vector<storage::JobFile> files) {
    storage::JobStore jobs(ctx_.db());
    const auto claimed = jobs.claimNext();
    ASSERT_EQ(claimed->id, id);
    storage::JobOutcome outcome;
    outcome.state = state;
    outcome.result = result.dump();
    outcome.files = std::move(files);
    ASSERT_TRUE(jobs.finish(claimed->id, claimed->attempts, outcome));
  }
  std::int64_t solvedLto(double speed, const json& options = json::object()) {
    const std::int64_t id = submit({{"type", "lto"}, {"track_id", track_}, {"options", options}});
    finish(id, storage::JobState::Succeeded,
           {{"lap_time_s", length_ / speed}, {"scheme", "hermite-simpson"}},
           {{api::kRaceLineJsonFile, "application/json", constantSpeedRaceLineJson(length_, speed),
             "hash"}});
    return id;
  }
  // A log at kDrivenSpeed from half way round: the line at length/2/8 s, then two laps and a
  // second of the third; every 40th step misses the 25 ms deadline.
  std::string drivenLog(double extra_s = 1.0) const {
    SimResult run;
    const double duration = 0.5 * length_ / kDrivenSpeed + 2.0 * length_ / kDrivenSpeed + extra_s;
    for (int k = 0; k * kStep <= duration; ++k) {
      SimLogRow row;
      row.time = k * kStep;
      row.s = std::fmod(0.5 * length_ + kDrivenSpeed * row.time, length_);
      row.vx = kDrivenSpeed;
      row.vy = 0.1;
      row.r = 0.5;
      row.T = 0.2;
      row.n = 0.25;
      row.solve_time_ms = k % 40 == 0 ? 30.0 : 2.0;
      run.log.push_back(row);
    }
    std::ostringstream out;
    writeSimLogCsv(out, run);
    return out.str();
  }
  std::int64_t finishedSim(std::int64_t lto, double extra_s = 1.0) {
    const std::int64_t id = submit({{"type", "sim"}, {"lto_job_id", lto}});
    finish(id, storage::JobState::Succeeded,
           {{"status", "completed"},
            {"plant", "model"},
            {"lap_times_s", {length_ / kDrivenSpeed, length_ / kDrivenSpeed}}},
           {{api::kSimLogFile, "text/csv", drivenLog(extra_s), "hash"}});
    return id;
  }
  json analysis(std::int64_t id, const std::map<std::string, std::string>& query = {}) {
    api::ApiRequest r;
    r.method = "GET";
    r.path_params["id"] = std::to_string(id);
    for (const auto& [k, v] : query) r.query[k] = v;
    return json::parse(api::getJobAnalysis(ctx_, r).body);
  }
  api::ApiRequest compare(std::int64_t a, std::int64_t b,
                          const std::map<std::string, std::string>& query = {}) {
    api::ApiRequest r;
    r.method = "GET";
    r.query["a"] = std::to_string(a);
    r.query["b"] = std::to_string(b);
    for (const auto& [k, v] : query) r.query[k] = v;
    return r;
  }

  std::int64_t track_ = 0;
  double length_ = 0.0;
};

TEST_F(ApiAnalysisTest, ASimLapAgainstItsPlan) {
  const std::int64_t lto = solvedLto(kPlanSpeed);
  const std::int64_t sim = finishedSim(lto);
  const json a = analysis(sim);
  EXPECT_EQ(a.at("kind"), "sim");
  EXPECT_EQ(a.at("plan_job_id"), lto);
  const double lap = length_ / kDrivenSpeed;
  const double plan = length_ / kPlanSpeed;
  ASSERT_EQ(a.at("laps").size(), 3u);
  for (int k = 0; k < 2; ++k) {
    const json& l = a.at("laps")[k];
    EXPECT_TRUE(l.at("complete").get<bool>());
    EXPECT_NEAR(l.at("lap_time_s").get<double>(), lap, 1e-6);
    EXPECT_NEAR(l.at("gap_to_plan_s").get<double>(), lap - plan, 1e-6);
    EXPECT_NEAR(l.at("gap_to_plan_pct").get<double>(), 25.0, 1e-6);  // 10/8 - 1
    EXPECT_NEAR(l.at("max_abs_n_m").get<double>(), 0.25, 1e-12);
    // One row in 40 over 25 ms: a lap of lap/kStep rows has about that many over 40.
    EXPECT_NEAR(l.at("deadline_misses").get<double>(), lap / kStep / 40.0, 1.5);
    EXPECT_DOUBLE_EQ(l.at("solve_ms_max").get<double>(), 30.0);
  }
  EXPECT_FALSE(a.at("laps")[2].at("complete").get<bool>());
  // The fastest complete lap by default: both are equal, the first wins.
  EXPECT_EQ(a.at("lap"), 1);
  EXPECT_EQ(analysis(sim, {{"lap", "2"}}).at("lap"), 2);

  const json& c = a.at("channels");
  for (const char* key : {"s_m", "time_s", "vx_mps", "delta_rad", "throttle", "n_m", "ax_mps2",
                          "ay_mps2", "solve_time_ms"}) {
    ASSERT_TRUE(c.contains(key)) << key;
    EXPECT_EQ(c.at(key).size(), c.at("s_m").size()) << key;
  }
  // a_y = v_x r = 4 m/s^2, a_x = -v_y r = -0.05 m/s^2 in steady state.
  EXPECT_NEAR(c.at("ay_mps2")[10].get<double>(), 4.0, 1e-9);
  EXPECT_NEAR(c.at("ax_mps2")[10].get<double>(), -0.05, 1e-9);
  EXPECT_TRUE(a.contains("plan"));

  // t_lap(s) - t_plan(s) = s/8 - s/10 = s/40.
  const json& delta = a.at("delta_to_plan");
  ASSERT_GT(delta.at("s_m").size(), 50u);
  for (std::size_t k = 0; k < delta.at("s_m").size(); ++k) {
    const double s = delta.at("s_m")[k].get<double>();
    EXPECT_NEAR(delta.at("delta_t_s")[k].get<double>(), s / 40.0, 1e-6) << "at s = " << s;
  }

  // The sector table: corners are found on the plan, which never slows (a constant 10 m/s), so
  // FSG has none and the lap is one sector; every sector's delta is its length over 40 m/s.
  const json& sectors = a.at("sectors");
  EXPECT_EQ(sectors.at("source"), "corners");
  ASSERT_EQ(sectors.at("items").size(), 1u);
  EXPECT_EQ(sectors.at("items")[0].at("name"), "lap");
  double total = 0.0;
  int number = 1;
  for (const json& item : sectors.at("items")) {
    EXPECT_EQ(item.at("number"), number++);
    const double length = item.at("s_end_m").get<double>() - item.at("s_start_m").get<double>();
    EXPECT_NEAR(item.at("time_s").get<double>(), length / kDrivenSpeed, 1e-6) << item.dump();
    EXPECT_NEAR(item.at("plan").at("time_s").get<double>(), length / kPlanSpeed, 1e-6);
    EXPECT_NEAR(item.at("delta_s").get<double>(), length / 40.0, 1e-6);
    EXPECT_DOUBLE_EQ(item.at("v_min_mps").get<double>(), kDrivenSpeed);
    total += item.at("time_s").get<double>();
  }
  EXPECT_NEAR(total, lap, 1e-6);
  const json equal = analysis(sim, {{"sectors", "4"}}).at("sectors");
  EXPECT_EQ(equal.at("source"), "equal");
  EXPECT_EQ(equal.at("items").size(), 4u);
  EXPECT_EQ(equal.at("items")[3].at("name"), "S4");
  const json user = analysis(sim, {{"sector_starts", "50,120.5"}}).at("sectors");
  EXPECT_EQ(user.at("source"), "user");
  ASSERT_EQ(user.at("items").size(), 3u);
  EXPECT_DOUBLE_EQ(user.at("items")[1].at("s_start_m").get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(user.at("items")[1].at("s_end_m").get<double>(), 120.5);

  // The g-g diagram: the lap's points and the car's envelope at the nearest multiple of 5 m/s.
  const json& gg = a.at("gg");
  EXPECT_EQ(gg.at("points").at("ax_mps2").size(), c.at("s_m").size());
  ASSERT_EQ(gg.at("envelopes").size(), 1u);
  EXPECT_DOUBLE_EQ(gg.at("envelopes")[0].at("vx_mps").get<double>(), 10.0);
  EXPECT_GT(gg.at("envelopes")[0].at("max_ay_mps2").get<double>(), 4.0);
}

// A run ends in the step that completes its last lap, before a row past the line is logged: the
// log alone would leave lap 2 unfinished; the simulator's own lap time finishes it.
TEST_F(ApiAnalysisTest, TheSimulatorsLapTimesFinishALapItsLogEndsBeforeTheLine) {
  const std::int64_t sim = finishedSim(solvedLto(kPlanSpeed), -0.5 * kStep);
  const json a = analysis(sim);
  ASSERT_EQ(a.at("laps").size(), 2u);
  const json& last = a.at("laps")[1];
  EXPECT_TRUE(last.at("complete").get<bool>());
  EXPECT_DOUBLE_EQ(last.at("lap_time_s").get<double>(), length_ / kDrivenSpeed);
  EXPECT_EQ(analysis(sim, {{"lap", "2"}}).at("sectors").at("items")[0].contains("delta_s"), true);
}

TEST_F(ApiAnalysisTest, AnLtoJobIsOneLapWithoutAPlanOfItsOwn) {
  const std::int64_t lto = solvedLto(kPlanSpeed);
  const json a = analysis(lto);
  EXPECT_EQ(a.at("kind"), "lto");
  ASSERT_EQ(a.at("laps").size(), 1u);
  EXPECT_NEAR(a.at("laps")[0].at("lap_time_s").get<double>(), length_ / kPlanSpeed, 1e-9);
  EXPECT_FALSE(a.contains("plan"));
  EXPECT_FALSE(a.contains("delta_to_plan"));
  EXPECT_FALSE(a.at("channels").contains("solve_time_ms"));
  EXPECT_EQ(a.at("gg").at("envelopes").size(), 1u);  // 10 m/s
}

TEST_F(ApiAnalysisTest, CompareASimLapWithItsPlanAndNameWhatDiffers) {
  const std::int64_t lto = solvedLto(kPlanSpeed);
  const std::int64_t sim = finishedSim(lto);
  const json c = json::parse(api::compareJobs(ctx_, compare(lto, sim)).body);
  EXPECT_NEAR(c.at("delta_s").get<double>(), length_ / kDrivenSpeed - length_ / kPlanSpeed, 1e-6);
  EXPECT_EQ(c.at("faster"), "a");
  EXPECT_EQ(c.at("b").at("type"), "sim");
  EXPECT_EQ(c.at("b").at("lap"), 1);
  EXPECT_EQ(c.at("b").at("lto_job_id"), lto);
  EXPECT_EQ(c.at("sector_source"), "corners");
  for (const json& d : c.at("sectors")) {
    const double length = d.at("s_end_m").get<double>() - d.at("s_start_m").get<double>();
    EXPECT_NEAR(d.at("delta_s").get<double>(), length / 40.0, 1e-6);
    EXPECT_EQ(d.at("faster"), "a");
    EXPECT_DOUBLE_EQ(d.at("b").at("v_entry_mps").get<double>(), kDrivenSpeed);
  }
  const json& differences = c.at("differences");
  ASSERT_EQ(differences.size(), 1u) << differences.dump();
  EXPECT_EQ(differences[0].at("name"), "type");
  EXPECT_EQ(differences[0].at("b"), "sim");

  // Two LTO jobs that differ in one option: the option is named with both values.
  const std::int64_t capped = solvedLto(kDrivenSpeed, {{"vx_max_mps", 8.0}});
  const json two = json::parse(api::compareJobs(ctx_, compare(lto, capped)).body);
  ASSERT_EQ(two.at("differences").size(), 1u) << two.at("differences").dump();
  EXPECT_EQ(two.at("differences")[0].at("name"), "options.vx_max_mps");
  EXPECT_TRUE(two.at("differences")[0].at("a").is_null());
  EXPECT_EQ(two.at("differences")[0].at("b"), 8.0);
  // Two laps of one sim.
  const json laps = json::parse(api::compareJobs(ctx_, compare(sim, sim, {{"lap_b", "2"}})).body);
  EXPECT_NEAR(laps.at("delta_s").get<double>(), 0.0, 1e-6);
  EXPECT_EQ(laps.at("b").at("lap"), 2);
}

TEST_F(ApiAnalysisTest, WhatCannotBeAnalysedIsANamedProblem) {
  const std::int64_t lto = solvedLto(kPlanSpeed);
  const std::int64_t sim = finishedSim(lto);
  const std::int64_t queued = submit({{"type", "sim"}, {"lto_job_id", lto}});
  json p = problemOf([&] { analysis(queued); }, 409);
  EXPECT_EQ(p.at("type"), "/problems/job_not_finished");
  p = problemOf([&] { analysis(999); }, 404);
  p = problemOf([&] { analysis(sim, {{"lap", "4"}}); }, 400);
  EXPECT_EQ(p.at("parameter"), "lap");
  p = problemOf([&] { api::compareJobs(ctx_, compare(lto, sim, {{"lap_b", "3"}})); }, 422);
  EXPECT_EQ(p.at("type"), "/problems/lap_not_completed");
  EXPECT_EQ(p.at("parameter"), "lap_b");
  p = problemOf([&] { api::compareJobs(ctx_, compare(lto, queued)); }, 409);
  EXPECT_EQ(p.at("parameter"), "b");
  p = problemOf([&] { analysis(sim, {{"sectors", "4"}, {"sector_starts", "10"}}); }, 400);
  EXPECT_EQ(p.at("parameter"), "sector_starts");
  p = problemOf([&] { analysis(sim, {{"sector_starts", "50,abc"}}); }, 400);
  EXPECT_NE(p.at("detail").get<std::string>().find("abc"), std::string::npos);
  p = problemOf([&] { analysis(sim, {{"sector_starts", "120,50"}}); }, 400);
  EXPECT_NE(p.at("detail").get<std::string>().find("sector start 2"), std::string::npos);
  p = problemOf([&] { analysis(sim, {{"sectors", "2"}}); }, 400);
  EXPECT_EQ(p.at("parameter"), "sectors");
}

TEST_F(ApiAnalysisTest, AnUploadedLogIsAnalysedAgainstTheLineItDrove) {
  const std::int64_t lto = solvedLto(kPlanSpeed);
  api::ApiRequest r;
  r.method = "POST";
  r.query["lto_job_id"] = std::to_string(lto);
  r.body = drivenLog();
  const json a = json::parse(api::analyseUploadedLog(ctx_, r).body);
  EXPECT_EQ(a.at("kind"), "log");
  EXPECT_TRUE(a.at("job_id").is_null());
  EXPECT_EQ(a.at("laps").size(), 3u);
  EXPECT_NEAR(a.at("laps")[0].at("gap_to_plan_pct").get<double>(), 25.0, 1e-6);

  // Line 4 of the log is cut short.
  std::string broken = r.body;
  std::size_t at = 0;
  for (int line = 0; line < 3; ++line) at = broken.find('\n', at) + 1;
  broken.insert(at, "1,2\n");
  api::ApiRequest bad = r;
  bad.body = broken;
  json p = problemOf([&] { api::analyseUploadedLog(ctx_, bad); }, 400);
  EXPECT_EQ(p.at("type"), "/problems/unreadable_log");
  EXPECT_EQ(p.at("line"), 4);
  bad.body =
      "time_s,s_m,n_m,vx_mps,vy_mps,r_radps,delta_rad,T\n0,10,0,1,0,0,0,0\n1,11,0,1,0,0,0,0\n";
  p = problemOf([&] { api::analyseUploadedLog(ctx_, bad); }, 422);
  EXPECT_EQ(p.at("type"), "/problems/no_lap");
  bad.body.clear();
  p = problemOf([&] { api::analyseUploadedLog(ctx_, bad); }, 400);
  bad.body = r.body;
  bad.query.erase("lto_job_id");
  p = problemOf([&] { api::analyseUploadedLog(ctx_, bad); }, 400);
  EXPECT_EQ(p.at("parameter"), "lto_job_id");
}

}  // namespace
}  // namespace pitwall::testing
