#include "solver/raceline/race_line_comparison.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace pitwall {
namespace {

// A lap of a 100 m track sampled every metre, driving speed(s) piecewise constant, so its time
// at every sample is exact: the sum of segment length / speed.
LapProfile lapAt(double (*speed)(double)) {
  LapProfile lap;
  double t = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double s = i;
    lap.s.push_back(s);
    lap.time.push_back(t);
    lap.vx.push_back(speed(s + 0.5));
    t += 1.0 / speed(s + 0.5);
  }
  lap.lap_time_s = t;
  return lap;
}

double tenEverywhere(double) {
  return 10.0;
}
// B: faster in sector 2 (20..30 m), much slower in sector 6 (60..70 m), a little faster in
// sector 8 (80..90 m), as fast as A elsewhere.
double variedB(double s) {
  if (s >= 20 && s < 30) return 20.0;
  if (s >= 60 && s < 70) return 5.0;
  if (s >= 80 && s < 90) return 12.5;
  return 10.0;
}

TEST(RaceLineComparison, ConstantSpeedsGiveTheAnalyticDelta) {
  // A at 10 m/s, B at 20 m/s: t_a = s/10, t_b = s/20, so delta(s) = -s/20 and each 10 m sector
  // gives B 0.5 s.
  const LapProfile a = lapAt(tenEverywhere);
  const LapProfile b = lapAt([](double) { return 20.0; });
  const RaceLineComparison c = compareRaceLines(a, b, 100.0, {201, equalSectors(100.0, 10)});
  EXPECT_NEAR(c.lap_time_a_s, 10.0, 1e-12);
  EXPECT_NEAR(c.lap_time_b_s, 5.0, 1e-12);
  EXPECT_NEAR(c.delta_s, -5.0, 1e-12);
  ASSERT_EQ(c.s.size(), 201u);
  for (std::size_t k = 0; k < c.s.size(); ++k) {
    EXPECT_NEAR(c.s[k], 0.5 * static_cast<double>(k), 1e-12);
    EXPECT_NEAR(c.delta_t[k], -c.s[k] / 20.0, 1e-9) << "at s = " << c.s[k];
    EXPECT_NEAR(c.vx_a[k], 10.0, 1e-12);
    EXPECT_NEAR(c.vx_b[k], 20.0, 1e-12);
  }
  ASSERT_EQ(c.sectors.size(), 10u);
  for (const SectorDelta& d : c.sectors) {
    EXPECT_NEAR(d.sector.s_end_m - d.sector.s_start_m, 10.0, 1e-12);
    EXPECT_NEAR(d.a.time_s, 1.0, 1e-9);
    EXPECT_NEAR(d.b.time_s, 0.5, 1e-9);
    EXPECT_NEAR(d.delta_s, -0.5, 1e-9);
    EXPECT_NEAR(d.a.v_entry_mps, 10.0, 1e-12);
    EXPECT_NEAR(d.b.v_min_mps, 20.0, 1e-12);
  }
}

TEST(RaceLineComparison, LargestSectorsAreWhereTimeIsWonAndLost) {
  const RaceLineComparison c = compareRaceLines(lapAt(tenEverywhere), lapAt(variedB), 100.0);
  // Sector 2: 0.5 s instead of 1 s; sector 6: 2 s; sector 8: 0.8 s. Lap: 10 - 0.5 + 1 - 0.2.
  EXPECT_NEAR(c.delta_s, 0.3, 1e-9);
  ASSERT_EQ(c.largest.size(), 3u);
  // Sectors are numbered from 1 at the start line: 60..70 m is the seventh, S7.
  EXPECT_EQ(c.largest[0].sector.number, 7);
  EXPECT_EQ(c.largest[0].sector.name, "S7");
  EXPECT_NEAR(c.largest[0].delta_s, 1.0, 1e-9);
  EXPECT_NEAR(c.largest[0].sector.s_start_m, 60.0, 1e-12);
  // B's slowest point in it: 5 m/s from its start.
  EXPECT_NEAR(c.largest[0].b.v_min_mps, 5.0, 1e-12);
  EXPECT_NEAR(c.largest[0].b.s_min_m, 60.0, 0.5 + 1e-12);
  EXPECT_EQ(c.largest[1].sector.number, 3);
  EXPECT_NEAR(c.largest[1].delta_s, -0.5, 1e-9);
  EXPECT_EQ(c.largest[2].sector.number, 9);
  EXPECT_NEAR(c.largest[2].delta_s, -0.2, 1e-9);
  // The cumulative difference: flat, down 0.5 s through sector 2, up 1 s through sector 6.
  const RaceLineComparison fine =
      compareRaceLines(lapAt(tenEverywhere), lapAt(variedB), 100.0, {101, {}});
  EXPECT_NEAR(fine.delta_t[20], 0.0, 1e-9);
  EXPECT_NEAR(fine.delta_t[30], -0.5, 1e-9);
  EXPECT_NEAR(fine.delta_t[60], -0.5, 1e-9);
  EXPECT_NEAR(fine.delta_t[70], 0.5, 1e-9);
  EXPECT_NEAR(fine.delta_t[100], 0.3, 1e-9);
  EXPECT_NEAR(fine.vx_b[65], 5.0, 1e-12);
  double sum = 0.0;
  for (const SectorDelta& d : c.sectors) sum += d.delta_s;
  EXPECT_NEAR(sum, c.delta_s, 1e-9);
}

TEST(RaceLineComparison, WrapsAcrossTheStartLineWhenTheFirstPointIsPastIt) {
  // The same constant-speed lap sampled from s = 0.4 m on: time still counts from s = 0.
  LapProfile a;
  for (int i = 0; i < 100; ++i) {
    a.s.push_back(i + 0.4);
    a.time.push_back((i + 0.4) / 10.0 + 7.0);  // any time origin
    a.vx.push_back(10.0);
  }
  a.lap_time_s = 10.0;
  LapProfile b = a;
  for (double& t : b.time) t = (t - 7.0) * 2.0;
  for (double& v : b.vx) v = 5.0;
  b.lap_time_s = 20.0;
  const RaceLineComparison c = compareRaceLines(a, b, 100.0, {11, equalSectors(100.0, 4)});
  for (std::size_t k = 0; k < c.s.size(); ++k) EXPECT_NEAR(c.delta_t[k], c.s[k] / 10.0, 1e-9);
  EXPECT_NEAR(c.sectors[0].delta_s, 2.5, 1e-9);
}

TEST(RaceLineComparison, RefusesWhatIsNotALapOfThisTrack) {
  const LapProfile good = lapAt(tenEverywhere);
  auto message = [&](LapProfile bad, double length = 100.0) {
    try {
      compareRaceLines(good, bad, length);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("<accepted>");
  };
  LapProfile shorter = good;
  shorter.vx.pop_back();
  EXPECT_NE(message(shorter).find("line B"), std::string::npos);
  LapProfile backwards = good;
  backwards.s[5] = backwards.s[4];
  EXPECT_NE(message(backwards).find("line B point 5"), std::string::npos);
  EXPECT_NE(message(good, 50.0).find("outside the track"), std::string::npos);
  LapProfile no_lap = good;
  no_lap.lap_time_s = 0.0;
  EXPECT_NE(message(no_lap).find("lap time"), std::string::npos);
  EXPECT_THROW(compareRaceLines(good, good, 100.0, {1, {}}), std::invalid_argument);
  EXPECT_THROW(equalSectors(100.0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace pitwall
