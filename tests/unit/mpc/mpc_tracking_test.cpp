// MPC-Curv on the two simplest roads, where the right answer is known without the controller:
// on a circle the car must settle at the LTO's steady cornering speed on the LTO's line, and on
// the straights of a stadium capped at the car's v_x,max it must run at that cap, straight.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "solver/lto/lto_solver.hpp"
#include "solver/mpc/closed_loop.hpp"
#include "solver/raceline/race_line.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall {
namespace {

Track circle(double radius, double half_width) {
  std::vector<CenterlinePoint> points;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * M_PI * i / n;
    points.push_back({radius * std::cos(t), radius * std::sin(t), half_width, half_width});
  }
  return Track::fromCenterline(points);
}

// Two 120 m straights joined by half circles of radius 25 m, counter-clockwise.
Track stadium(double half_width) {
  const double straight = 120.0, radius = 25.0, step = 1.0;
  std::vector<CenterlinePoint> points;
  for (double x = 0.0; x < straight; x += step)
    points.push_back({x, -radius, half_width, half_width});
  for (double a = -M_PI / 2; a < M_PI / 2; a += step / radius) {
    points.push_back(
        {straight + radius * std::cos(a), radius * std::sin(a), half_width, half_width});
  }
  for (double x = straight; x > 0.0; x -= step)
    points.push_back({x, radius, half_width, half_width});
  for (double a = M_PI / 2; a < 3 * M_PI / 2; a += step / radius) {
    points.push_back({radius * std::cos(a), radius * std::sin(a), half_width, half_width});
  }
  return Track::fromCenterline(points);
}

struct RaceRun {
  LtoResult lto;
  SimResult sim;
};

RaceRun raceIt(const Track& track, const VehicleParams& car, int laps) {
  RaceRun run;
  LtoOptions o;
  o.nodes = 400;
  run.lto = solveLto(track, car, o);
  EXPECT_TRUE(run.lto.solved()) << run.lto.message;
  if (!run.lto.solved()) return run;
  ClosedLoopOptions c;
  c.sim.laps = laps;
  c.sim.max_time_s = 200.0;
  run.sim = runClosedLoop(track, car, raceLineFromResult(run.lto), c);
  EXPECT_EQ(run.sim.status, SimStatus::Completed) << run.sim.message;
  return run;
}

TEST(MpcCurvTracking, CircleAtTheSteadyCorneringSpeed) {
  const Track track = circle(15.0, 2.0);
  const RaceRun run = raceIt(track, defaultVehicle(), 3);
  ASSERT_FALSE(run.sim.log.empty());
  double lto_v = 0.0;
  for (const RaceLinePoint& p : run.lto.points)
    lto_v += p.vx / static_cast<double>(run.lto.points.size());
  // The last lap: the start transient is over.
  const double t_last = run.sim.sim_time_s - run.sim.lap_times_s.back();
  double v = 0.0, n_dev = 0.0;
  int count = 0;
  for (const SimLogRow& row : run.sim.log) {
    if (row.time < t_last) continue;
    v += row.vx;
    n_dev = std::max(n_dev, std::fabs(row.n - run.lto.points.front().n));
    ++count;
  }
  ASSERT_GT(count, 100);
  v /= count;
  EXPECT_NEAR(v, lto_v, 0.03 * lto_v) << "closed-loop speed on the circle";
  EXPECT_NEAR(run.sim.lap_times_s.back(), run.lto.lap_time_s, 0.03 * run.lto.lap_time_s);
  EXPECT_LT(n_dev, 0.3) << "the LTO's circle is a constant offset; the car must hold it";
}

TEST(MpcCurvTracking, StraightAtTheSpeedCap) {
  VehicleParams car = defaultVehicle();
  car.vx_max = 12.0;  // well below what the grip allows on the 25 m turns (about 17 m/s)
  const Track track = stadium(2.5);
  const RaceRun run = raceIt(track, car, 2);
  ASSERT_FALSE(run.sim.log.empty());
  // Middle 80 m of the lower straight (s in [20, 100] from the start), second lap.
  const double t_second = run.sim.lap_times_s.front();
  int count = 0;
  for (const SimLogRow& row : run.sim.log) {
    if (row.time < t_second || row.s < 20.0 || row.s > 100.0) continue;
    EXPECT_NEAR(row.vx, 12.0, 0.25) << "s = " << row.s;
    EXPECT_LT(std::fabs(row.mu), 0.02) << "heading off the straight at s = " << row.s;
    EXPECT_LE(row.vx, 12.0 + 0.05) << "past the car's v_x,max at s = " << row.s;
    ++count;
  }
  EXPECT_GT(count, 100);
}

}  // namespace
}  // namespace pitwall
