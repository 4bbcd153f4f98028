// Corner sectors on a stadium worked out by hand: two half circles joined by straights, a lap
// that brakes 10 m before each arc and accelerates for 20 m after it. The corners must run from
// the braking points to the arcs' ends, the straights between, cut at the start line.
#include "solver/analysis/lap_sectors.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace pitwall {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kRadius = 10.0;
constexpr double kArc = kPi * kRadius;
// From the start line: 25 m straight, arc, 50 m straight, arc, 25 m straight.
constexpr double kArc1 = 25.0;
constexpr double kArc2 = 25.0 + kArc + 50.0;
constexpr double kLength = 100.0 + 2.0 * kArc;

bool onArc(double s) {
  return (s >= kArc1 && s < kArc1 + kArc) || (s >= kArc2 && s < kArc2 + kArc);
}

CurvatureProfile stadium() {
  CurvatureProfile c;
  for (double s = 0.0; s < kLength; s += 0.1) {
    c.s.push_back(s);
    c.kappa.push_back(onArc(s) ? 1.0 / kRadius : 0.0);
  }
  return c;
}

// 20 m/s on the straights, 8 m/s on the arcs, linear ramps: 10 m of braking, 20 m of drive.
double speedAt(double s) {
  double v = 20.0;
  for (const double arc : {kArc1, kArc2}) {
    const double end = arc + kArc;
    if (s >= arc - 10.0 && s < arc) v = std::min(v, 8.0 + 12.0 * (arc - s) / 10.0);
    if (s >= arc && s < end) v = 8.0;
    if (s >= end && s < end + 20.0) v = std::min(v, 8.0 + 12.0 * (s - end) / 20.0);
  }
  return v;
}

LapProfile profileOf(double (*speed)(double)) {
  LapProfile lap;
  double t = 0.0;
  for (double s = 0.0; s < kLength; s += 0.1) {
    if (!lap.s.empty()) t += 0.1 * 2.0 / (speed(s) + speed(lap.s.back()));
    lap.s.push_back(s);
    lap.time.push_back(t);
    lap.vx.push_back(speed(s));
  }
  lap.lap_time_s = t + (kLength - lap.s.back()) * 2.0 / (speed(lap.s.back()) + speed(0.0));
  return lap;
}

TEST(LapSectors, CornersRunFromTheBrakingPointToTheExit) {
  const PeriodicLap lap(profileOf(speedAt), kLength, "reference");
  // 10 m/s^2 at 20 m/s: corners are where |kappa| >= 0.025 1/m, the arcs.
  const CornerDetection d = cornerSectors(stadium(), kLength, lap, 10.0);
  EXPECT_NEAR(d.top_speed_mps, 20.0, 1e-9);
  EXPECT_NEAR(d.curvature_threshold_per_m, 0.025, 1e-9);
  ASSERT_EQ(d.sectors.size(), 5u);
  const double tolerance = 1.0;  // the detection grid and the curvature's interpolation
  struct Expected {
    const char* name;
    SectorKind kind;
    double s0, s1;
  };
  const Expected expected[] = {
      {"start-T1", SectorKind::Straight, 0.0, kArc1 - 10.0},
      {"T1", SectorKind::Corner, kArc1 - 10.0, kArc1 + kArc},
      {"T1-T2", SectorKind::Straight, kArc1 + kArc, kArc2 - 10.0},
      {"T2", SectorKind::Corner, kArc2 - 10.0, kArc2 + kArc},
      {"T2-finish", SectorKind::Straight, kArc2 + kArc, kLength},
  };
  for (std::size_t k = 0; k < 5; ++k) {
    const Sector& s = d.sectors[k];
    EXPECT_EQ(s.number, static_cast<int>(k) + 1);
    EXPECT_EQ(s.name, expected[k].name) << "sector " << k + 1;
    EXPECT_EQ(s.kind, expected[k].kind) << s.name;
    EXPECT_NEAR(s.s_start_m, expected[k].s0, tolerance) << s.name;
    EXPECT_NEAR(s.s_end_m, expected[k].s1, tolerance) << s.name;
    if (k > 0) {
      EXPECT_DOUBLE_EQ(s.s_start_m, d.sectors[k - 1].s_end_m);
    }
  }
  EXPECT_EQ(d.sectors[1].corner, 1);
  EXPECT_EQ(d.sectors[3].corner, 2);
  EXPECT_DOUBLE_EQ(d.sectors.front().s_start_m, 0.0);
  EXPECT_DOUBLE_EQ(d.sectors.back().s_end_m, kLength);

  // The corner's table: entered at 20 m/s, 8 m/s at its apex (the arc), out at 8 m/s.
  const SectorTime t1 = sectorTime(lap, d.sectors[1]);
  EXPECT_NEAR(t1.v_entry_mps, 20.0, 0.5);
  EXPECT_NEAR(t1.v_min_mps, 8.0, 1e-9);
  EXPECT_GE(t1.s_min_m, kArc1 - 0.1);
  EXPECT_LE(t1.s_min_m, kArc1 + kArc);
  EXPECT_NEAR(t1.v_exit_mps, 8.0, 0.5);
  // Ten metres of braking from 20 to 8 m/s (mean 14 m/s) and the arc at 8 m/s.
  EXPECT_NEAR(t1.time_s, 10.0 / 14.0 + kArc / 8.0, 0.1);
  double total = 0.0;
  for (const Sector& s : d.sectors) total += sectorTime(lap, s).time_s;
  EXPECT_NEAR(total, lap.lapTime(), 1e-9);
}

TEST(LapSectors, ATrackWithoutCornersIsOneSector) {
  const PeriodicLap lap(profileOf(speedAt), kLength, "reference");
  CurvatureProfile gentle = stadium();
  for (double& k : gentle.kappa) k *= 0.1;  // 0.01 1/m, below 0.025
  const CornerDetection d = cornerSectors(gentle, kLength, lap, 10.0);
  ASSERT_EQ(d.sectors.size(), 1u);
  EXPECT_EQ(d.sectors[0].name, "lap");
  EXPECT_DOUBLE_EQ(d.sectors[0].s_end_m, kLength);
}

double flatOut(double) {
  return 20.0;
}

TEST(LapSectors, ABendTakenWithoutSlowingIsNoCorner) {
  // The arcs are above the threshold, but this reference never lifts: no braking, no corner.
  const PeriodicLap lap(profileOf(flatOut), kLength, "reference");
  const CornerDetection d = cornerSectors(stadium(), kLength, lap, 10.0);
  ASSERT_EQ(d.sectors.size(), 1u);
  EXPECT_EQ(d.sectors[0].name, "lap");
}

TEST(LapSectors, EqualAndUserSectorsTileTheLap) {
  const std::vector<Sector> equal = equalSectors(100.0, 4);
  ASSERT_EQ(equal.size(), 4u);
  EXPECT_EQ(equal[2].name, "S3");
  EXPECT_DOUBLE_EQ(equal[2].s_start_m, 50.0);
  const std::vector<Sector> user = userSectors(100.0, {10.0, 70.0});
  ASSERT_EQ(user.size(), 3u);
  EXPECT_EQ(user[1].name, "S2");
  EXPECT_DOUBLE_EQ(user[1].s_start_m, 10.0);
  EXPECT_DOUBLE_EQ(user[1].s_end_m, 70.0);
  EXPECT_DOUBLE_EQ(user[2].s_end_m, 100.0);
  EXPECT_THROW(equalSectors(100.0, 0), std::invalid_argument);
  EXPECT_THROW(userSectors(100.0, {70.0, 10.0}), std::invalid_argument);
  EXPECT_THROW(userSectors(100.0, {100.0}), std::invalid_argument);
  try {
    userSectors(100.0, {10.0, 0.0});
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sector start 2"), std::string::npos) << e.what();
  }
}

TEST(LapSectors, RefusesACurvatureProfileThatIsNotOfTheTrack) {
  const PeriodicLap lap(profileOf(speedAt), kLength, "reference");
  CurvatureProfile short_profile;
  short_profile.s = {0.0, 1.0};
  short_profile.kappa = {0.0, 0.0};
  EXPECT_THROW(cornerSectors(short_profile, kLength, lap, 10.0), std::invalid_argument);
  CurvatureProfile beyond = stadium();
  beyond.s.back() = kLength + 5.0;
  EXPECT_THROW(cornerSectors(beyond, kLength, lap, 10.0), std::invalid_argument);
}

}  // namespace
}  // namespace pitwall
