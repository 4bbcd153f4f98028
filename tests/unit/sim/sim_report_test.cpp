// The per-step CSV log and the summary JSON carry what the CLI and the service report.
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "sim_test_support.hpp"
#include "solver/sim/sim_report.hpp"
#include "solver/sim/simulator.hpp"

namespace pitwall {
namespace {

SimResult shortRun() {
  test::PurePursuitController driver(test::circleTrack(), defaultVehicle(), 8.0);
  SimOptions options;
  options.max_time_s = 0.5;
  return runSimulation(test::circleTrack(), defaultVehicle(), driver, options);
}

TEST(SimReport, CsvHasTheHeaderAndOneRowPerStep) {
  const SimResult result = shortRun();
  ASSERT_EQ(result.steps, 20);
  std::ostringstream out;
  writeSimLogCsv(out, result);
  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "time_s,s_m,n_m,mu_rad,vx_mps,vy_mps,r_radps,delta_rad,T,steer_rate_radps,"
            "throttle_rate_ps,solve_time_ms,qp_iterations,max_slack,x_m,y_m");
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 15) << line;
  }
  EXPECT_EQ(rows, result.steps);
}

TEST(SimReport, SummaryJsonHasTheFields) {
  SimResult result = shortRun();
  result.log[3].solve_time_ms = 30.0;  // one step over the 25 ms deadline
  const nlohmann::json j = simSummaryJson(result);
  EXPECT_EQ(j["status"], "time_limit");
  EXPECT_TRUE(j["lap_times_s"].is_array());
  EXPECT_TRUE(j["message"].is_string());
  EXPECT_TRUE(j["solve_ms"]["median"].is_number());
  EXPECT_TRUE(j["solve_ms"]["p99"].is_number());
  EXPECT_DOUBLE_EQ(j["solve_ms"]["max"].get<double>(), 30.0);
  EXPECT_EQ(j["deadline_misses"], 1);
  EXPECT_TRUE(j["max_track_violation_m"].is_number());
  EXPECT_EQ(j["steps"], 20);
  EXPECT_NEAR(j["sim_time_s"].get<double>(), 0.5, 1e-9);
  EXPECT_FALSE(j.contains("off_track"));
  EXPECT_FALSE(j.contains("learnt_grip"));  // no grip observer

  result.learnt_grip = SimResult::LearntGrip{0.91, 0.91, 33000.0, 2257, true};
  const nlohmann::json learnt = simSummaryJson(result)["learnt_grip"];
  EXPECT_EQ(learnt["samples"], 2257);
  EXPECT_EQ(learnt["determined"], true);
  EXPECT_DOUBLE_EQ(learnt["planned_grip_scale"].get<double>(), 0.91);
  EXPECT_DOUBLE_EQ(learnt["estimate"].get<double>(), 0.91);
  EXPECT_DOUBLE_EQ(learnt["information"].get<double>(), 33000.0);
  result.learnt_grip.reset();

  result.off_track = OffTrackEvent{1.0, 2.0, 3.0, 4.0, 0.2, true};
  result.status = SimStatus::OffTrack;
  const nlohmann::json off = simSummaryJson(result);
  EXPECT_EQ(off["status"], "off_track");
  EXPECT_EQ(off["off_track"]["side"], "left");
  EXPECT_DOUBLE_EQ(off["off_track"]["s_m"].get<double>(), 2.0);
}

TEST(SimReport, SolveTimeStatisticsUseMedianAndNearestRank) {
  std::vector<SimLogRow> log(200);
  for (std::size_t i = 0; i < log.size(); ++i) log[i].solve_time_ms = static_cast<double>(200 - i);
  const SolveTimeStats stats = solveTimeStats(log);
  EXPECT_DOUBLE_EQ(stats.median_ms, 100.5);
  EXPECT_DOUBLE_EQ(stats.p99_ms, 198.0);
  EXPECT_DOUBLE_EQ(stats.max_ms, 200.0);
  EXPECT_EQ(deadlineMisses(log, 0.025), 175);
  EXPECT_DOUBLE_EQ(solveTimeStats({}).max_ms, 0.0);
}

}  // namespace
}  // namespace pitwall
