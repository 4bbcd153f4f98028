// A log of a car driven at a constant 10 m/s round a 100 m track, written in the simulator's own
// format and read back: laps of 10 s, timed from the line as the simulator's lap timer times
// them, and the body-frame accelerations of a steady state worked out by hand.
#include "solver/analysis/driven_laps.hpp"

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "solver/sim/sim_report.hpp"

namespace pitwall {
namespace {

constexpr double kLength = 100.0;
constexpr double kSpeed = 10.0;
constexpr double kStep = 0.025;

// From s0 for `duration` seconds, with v_y = 0.5 m/s and r = 0.2 rad/s held.
std::string constantSpeedLog(double s0, double duration) {
  SimResult run;
  for (int k = 0; k * kStep <= duration + 1e-9; ++k) {
    SimLogRow row;
    row.time = k * kStep;
    row.s = std::fmod(s0 + kSpeed * row.time, kLength);
    row.vx = kSpeed;
    row.vy = 0.5;
    row.r = 0.2;
    row.n = 0.3 * std::sin(row.s);
    row.delta = 0.05;
    row.T = 0.2;
    row.solve_time_ms = k % 100 == 0 ? 30.0 : 1.0;
    run.log.push_back(row);
  }
  std::ostringstream out;
  writeSimLogCsv(out, run);
  return out.str();
}

TEST(DrivenLaps, LapsAreTimedFromTheLine) {
  // From s = 50 m: the out-lap reaches the line at 5 s; lap 1 is 5..15 s, lap 2 runs from 15 s
  // to the end of the log at 24 s.
  const DrivenLog log = parseDrivenLog(constantSpeedLog(50.0, 24.0), kLength);
  EXPECT_TRUE(log.has_solve_time);
  EXPECT_TRUE(log.has_position);
  const std::vector<DrivenLap> laps = splitDrivenLaps(log, kLength);
  ASSERT_EQ(laps.size(), 2u);
  EXPECT_TRUE(laps[0].complete);
  EXPECT_EQ(laps[0].number, 1);
  EXPECT_NEAR(laps[0].start_time_s, 5.0, 1e-9);
  EXPECT_NEAR(laps[0].lap_time_s, 10.0, 1e-9);
  EXPECT_FALSE(laps[1].complete);
  EXPECT_NEAR(laps[1].lap_time_s, 9.0, kStep + 1e-9);
  for (const LapSample& p : laps[0].samples) {
    // s from the line and time from the lap's start agree with the constant speed.
    EXPECT_NEAR(p.s_m, kSpeed * p.time_s, 1e-6);
    EXPECT_GE(p.s_m, 0.0);
    EXPECT_LE(p.s_m, kLength);
    // a_x = dv_x/dt - v_y r = -0.1, a_y = dv_y/dt + v_x r = 2 m/s^2.
    EXPECT_NEAR(p.ax, -0.1, 1e-9);
    EXPECT_NEAR(p.ay, 2.0, 1e-9);
  }
  const LapProfile profile = laps[0].profile(kLength);
  EXPECT_DOUBLE_EQ(profile.lap_time_s, 10.0);
  EXPECT_GT(profile.s.size(), 390u);
  EXPECT_THROW(laps[1].profile(kLength), std::invalid_argument);
}

TEST(DrivenLaps, AStartOnTheLineTimesFromTheFirstRow) {
  const std::vector<DrivenLap> laps =
      splitDrivenLaps(parseDrivenLog(constantSpeedLog(0.5, 20.0), kLength), kLength);
  ASSERT_GE(laps.size(), 2u);
  EXPECT_NEAR(laps[0].start_time_s, 0.0, 1e-12);
  // From s = 0.5 m the line is 9.95 s away.
  EXPECT_NEAR(laps[0].lap_time_s, 9.95, 1e-9);
  EXPECT_NEAR(laps[1].lap_time_s, 10.0, 1e-9);
}

// What the parser refuses, and where it says the fault is.
int faultLine(const std::string& csv, std::optional<double> length = kLength) {
  try {
    parseDrivenLog(csv, length);
  } catch (const DrivenLogError& e) {
    return e.line().value_or(-1);
  }
  ADD_FAILURE() << "no error for\n" << csv;
  return 0;
}

TEST(DrivenLog, BadLogsAreRefusedNamingTheLine) {
  const std::string header = "time_s,s_m,n_m,vx_mps,vy_mps,r_radps,delta_rad,T\n";
  const std::string good = header + "0,1,0,5,0,0,0,0\n0.1,1.5,0,5,0,0,0,0\n";
  EXPECT_EQ(parseDrivenLog(good, kLength).rows.size(), 2u);
  EXPECT_FALSE(parseDrivenLog(good, kLength).has_solve_time);
  // No T column.
  EXPECT_EQ(faultLine("time_s,s_m,n_m,vx_mps,vy_mps,r_radps,delta_rad\n0,1,0,5,0,0,0\n"), 1);
  EXPECT_EQ(faultLine(good + "0.2,2,0,x,0,0,0,0\n"), 4);
  EXPECT_EQ(faultLine(good + "0.1,2,0,5,0,0,0,0\n"), 4);    // time does not increase
  EXPECT_EQ(faultLine(good + "0.2,100,0,5,0,0,0,0\n"), 4);  // s past the track
  EXPECT_EQ(faultLine(good + "0.2,2,0,5,0,0,0\n"), 4);      // a field short
  EXPECT_EQ(faultLine(good + "0.2,2,0,5,0,0,0,nan\n"), 4);
  EXPECT_THROW(parseDrivenLog(""), DrivenLogError);
  EXPECT_THROW(parseDrivenLog(header + "0,1,0,5,0,0,0,0\n"), DrivenLogError);  // one row
  EXPECT_THROW(parseDrivenLog(good + good.substr(header.size()), kLength, 3), DrivenLogError);
}

}  // namespace
}  // namespace pitwall
