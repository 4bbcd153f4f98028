#include "clients/car/deadline_stats.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace pitwall::car {
namespace {

Command solved(double ms, CommandMode mode = CommandMode::Mpc) {
  Command c;
  c.mode = mode;
  c.ok = mode == CommandMode::Mpc;
  c.solve_ms = ms;
  return c;
}

TEST(CarDeadlineStats, EmptyRunHasNullTimes) {
  DeadlineStats stats(25.0);
  const DeadlineSummary s = stats.summary();
  EXPECT_EQ(s.steps, 0);
  EXPECT_FALSE(s.median_ms.has_value());
  const auto j = nlohmann::json::parse(stats.toJson());
  EXPECT_EQ(j["event"], "deadline_stats");
  EXPECT_TRUE(j["solve_ms"]["median"].is_null());
  EXPECT_TRUE(j["solve_ms"]["p99"].is_null());
  EXPECT_TRUE(j["solve_ms"]["max"].is_null());
  EXPECT_EQ(j["steps"], 0);
}

TEST(CarDeadlineStats, MedianP99MaxAndMisses) {
  DeadlineStats stats(25.0);
  // 1..100 ms in scrambled order: median 50.5, nearest-rank p99 = 99, max 100, 75 misses (26..100).
  for (int i = 0; i < 100; ++i) stats.add(solved(double((i * 37) % 100 + 1)), StopReason::None);
  const DeadlineSummary s = stats.summary();
  EXPECT_EQ(s.steps, 100);
  EXPECT_EQ(s.solves, 100);
  EXPECT_DOUBLE_EQ(*s.median_ms, 50.5);
  EXPECT_DOUBLE_EQ(*s.p99_ms, 99.0);
  EXPECT_DOUBLE_EQ(*s.max_ms, 100.0);
  EXPECT_EQ(s.deadline_misses, 75);
}

TEST(CarDeadlineStats, OddCountMedianAndSmallP99) {
  DeadlineStats stats(25.0);
  for (double ms : {3.0, 1.0, 2.0}) stats.add(solved(ms), StopReason::None);
  const DeadlineSummary s = stats.summary();
  EXPECT_DOUBLE_EQ(*s.median_ms, 2.0);
  EXPECT_DOUBLE_EQ(*s.p99_ms, 3.0);  // ceil(0.99 * 3) = 3rd smallest
  EXPECT_EQ(s.deadline_misses, 0);
}

TEST(CarDeadlineStats, ExactlyTheDeadlineIsNotAMiss) {
  DeadlineStats stats(25.0);
  stats.add(solved(25.0), StopReason::None);
  stats.add(solved(25.001), StopReason::None);
  EXPECT_EQ(stats.summary().deadline_misses, 1);
}

TEST(CarDeadlineStats, CountsModesAndReasonsStopsHaveNoSolveTime) {
  DeadlineStats stats(25.0);
  stats.add(solved(1.0), StopReason::None);
  stats.add(solved(2.0, CommandMode::Fallback), StopReason::None);
  Command stop;
  stop.mode = CommandMode::Stop;
  stats.add(stop, StopReason::Malformed);
  stats.add(stop, StopReason::Malformed);
  stats.add(stop, StopReason::Stale);
  stats.add(stop, StopReason::ControllerError);
  const DeadlineSummary s = stats.summary();
  EXPECT_EQ(s.steps, 6);
  EXPECT_EQ(s.solves, 2);
  EXPECT_EQ(s.mpc, 1);
  EXPECT_EQ(s.fallbacks, 1);
  EXPECT_EQ(s.stops, 4);
  EXPECT_EQ(s.malformed, 2);
  EXPECT_EQ(s.stale, 1);
  EXPECT_EQ(s.controller_errors, 1);
  EXPECT_DOUBLE_EQ(*s.max_ms, 2.0);
  const auto j = nlohmann::json::parse(stats.toJson());
  for (const char* key : {"steps", "solves", "solve_ms", "deadline_ms", "deadline_misses", "mpc",
                          "fallbacks", "stops", "malformed", "stale", "controller_errors"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["stops"], 4);
  EXPECT_DOUBLE_EQ(j["solve_ms"]["median"].get<double>(), 1.5);
}

}  // namespace
}  // namespace pitwall::car
