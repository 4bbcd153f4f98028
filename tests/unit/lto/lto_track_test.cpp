// LTO on a real FS track: every constraint holds at every collocation point and (to the
// refinement tolerance) between them, the loop closes, the exports carry what they promise, and
// solver failures come back as statuses.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "solver/lto/lto_initial_guess.hpp"
#include "solver/lto/lto_solver.hpp"
#include "solver/lto/race_line_export.hpp"
#include "solver/model/constraints.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "tests/unit/raceline/fsg_race_line.hpp"

namespace pitwall {
namespace {

const Track& fsg() {
  return test::fsgTrack();
}

const LtoResult& fsgSolution() {
  static const LtoResult result = [] {
    LtoOptions opt;
    opt.nodes = 400;
    return solveLto(fsg(), defaultVehicle(), opt);
  }();
  return result;
}

TEST(LtoTrack, FsgSolvesWithEveryConstraintHolding) {
  const LtoResult& r = fsgSolution();
  ASSERT_TRUE(r.solved()) << r.message;
  EXPECT_EQ(r.scheme, LtoScheme::HermiteSimpson);
  const VehicleParams p = defaultVehicle();
  // Dense export: never more than 0.5 m of centre line between rows.
  ASSERT_GT(r.points.size(), static_cast<std::size_t>(fsg().length() / 0.5));
  for (std::size_t i = 1; i < r.points.size(); ++i) {
    EXPECT_LE(r.points[i].s - r.points[i - 1].s, 0.5 + 1e-9);
  }
  // Between collocation points the constraints are not imposed: the interpolated line may pass
  // the LTO's bounds by the refinement tolerance (2 mm), which sit 5 mm inside the corridor, so
  // no exported row leaves the corridor (the edges less the car's edge margin).
  for (const RaceLinePoint& pt : r.points) {
    const State x{pt.n, pt.mu, pt.vx, pt.vy, pt.r, pt.delta, pt.T};
    const auto track = trackConstraints(p, x);
    const double left = fsg().widthLeft(pt.s) - p.edge_margin;
    const double right = fsg().widthRight(pt.s) - p.edge_margin;
    EXPECT_LE(track[0], left + 1e-6) << "s = " << pt.s;
    EXPECT_LE(track[1], left + 1e-6) << "s = " << pt.s;
    EXPECT_LE(track[2], right + 1e-6) << "s = " << pt.s;
    EXPECT_LE(track[3], right + 1e-6) << "s = " << pt.s;
    for (double fe : frictionEllipse(p, modelForces(p, x))) EXPECT_LE(fe, 1.02);
    EXPECT_LE(std::abs(pt.delta), p.steering_max + 1e-9);
    EXPECT_LE(std::abs(pt.steer_rate), p.steering_rate_max + 1e-9);
    EXPECT_LE(std::abs(pt.throttle_rate), p.throttle_rate_max + 1e-9);
    EXPECT_GE(pt.T, p.throttle_min - 1e-9);
    EXPECT_LE(pt.T, p.throttle_max + 1e-9);
    EXPECT_GE(pt.vx, p.vx_min - 1e-9);
  }
  EXPECT_LT(r.max_periodicity_error, 1e-6);
  EXPECT_LT(r.max_defect, 1e-6);
  EXPECT_LT(r.max_track_violation_m, 0.005);
  EXPECT_GE(r.min_corridor_clearance_m, 0.0);
}

TEST(LtoTrack, FsgIsFasterThanTheCentreLineProfileAndPhysicallyBounded) {
  const LtoResult& r = fsgSolution();
  ASSERT_TRUE(r.solved()) << r.message;
  const VehicleParams p = defaultVehicle();
  const LtoGrid grid = makeLtoGrid(fsg(), 400, LtoScheme::Euler, 0.0);
  // A looser bound: the centre line at a friction-limited profile with the full grip budget.
  double centre_time = 0.0;
  const std::vector<double> v = curvatureLimitedSpeed(p, grid, p.vx_max, 0.8);
  for (int k = 0; k < grid.pointCount(); ++k) centre_time += grid.pointGap(k) / v[k];
  EXPECT_LT(r.lap_time_s, centre_time);
  // Lateral acceleration never exceeds what the friction ellipse allows (lambda D g).
  const double a_cap = p.ellipse_scale * p.tire_front.D * p.gravity;
  for (const RaceLinePoint& pt : r.points) EXPECT_LE(std::abs(pt.ay), a_cap * 1.001);
  // Time stamps increase and end at the lap time.
  for (size_t k = 1; k < r.points.size(); ++k) EXPECT_GT(r.points[k].time, r.points[k - 1].time);
  EXPECT_LT(r.points.back().time, r.lap_time_s);
}

TEST(LtoTrack, TumExportHasTheTumLayoutAndClosesTheLoop) {
  const LtoResult& r = fsgSolution();
  ASSERT_TRUE(r.solved()) << r.message;
  std::ostringstream out;
  writeTumRaceLine(out, r);
  std::istringstream in(out.str());
  std::string line;
  std::vector<std::string> rows;
  bool header = false;
  while (std::getline(in, line)) {
    if (line == "# s_m; x_m; y_m; psi_rad; kappa_radpm; vx_mps; ax_mps2") header = true;
    if (!line.empty() && line[0] != '#') rows.push_back(line);
  }
  EXPECT_TRUE(header);
  ASSERT_EQ(rows.size(), r.points.size() + 1);
  auto field = [](const std::string& row, int i) {
    std::istringstream s(row);
    std::string f;
    for (int k = 0; k <= i; ++k) std::getline(s, f, ';');
    return std::stod(f);
  };
  EXPECT_DOUBLE_EQ(field(rows.front(), 1), field(rows.back(), 1));
  EXPECT_DOUBLE_EQ(field(rows.front(), 2), field(rows.back(), 2));
  EXPECT_GT(field(rows.back(), 0), 0.9 * fsg().length());
  // TUM heading: zero along +y. On FSG the car starts heading +x, so psi is close to -pi/2.
  EXPECT_NEAR(field(rows.front(), 3), -1.5707963, 0.35);
}

TEST(LtoTrack, JsonExportRefusesNonFiniteValues) {
  LtoResult r = fsgSolution();
  ASSERT_TRUE(r.solved());
  EXPECT_NO_THROW(raceLineToJson(r));
  r.points[7].vx = std::nan("");
  EXPECT_THROW(raceLineToJson(r), std::domain_error);
}

TEST(LtoTrack, IterationLimitIsAStatusNotALine) {
  LtoOptions opt;
  opt.nodes = 100;
  opt.max_iterations = 3;
  const LtoResult r = solveLto(fsg(), defaultVehicle(), opt);
  EXPECT_EQ(r.status, LtoStatus::IterationLimit);
  EXPECT_FALSE(r.solved());
  EXPECT_NE(r.message.find("3 iterations"), std::string::npos) << r.message;
}

// The job option max_cpu_time_s reaches Ipopt: a limit far below FSG's solve ends it there.
TEST(LtoTrack, CpuTimeLimitIsAStatusNotALine) {
  LtoOptions opt;
  opt.max_cpu_time_s = 0.02;
  const LtoResult r = solveLto(fsg(), defaultVehicle(), opt);
  EXPECT_EQ(r.status, LtoStatus::TimeLimit) << r.message;
  EXPECT_FALSE(r.solved());
  EXPECT_NE(r.message.find("CPU time limit"), std::string::npos) << r.message;
}

TEST(LtoTrack, ProgressCallbackReportsEveryIterationAndCanCancel) {
  LtoOptions opt;
  opt.nodes = 100;
  int calls = 0;
  const LtoResult r = solveLto(fsg(), defaultVehicle(), opt, [&](const LtoProgress& p) {
    EXPECT_EQ(p.iteration, calls);
    ++calls;
    return p.iteration < 4;
  });
  EXPECT_EQ(r.status, LtoStatus::Cancelled);
  EXPECT_EQ(calls, 5);
}

// Progress counts iterations as the result does and says which grid it is on: FSG's default
// Hermite-Simpson solve with its refinement rounds.
TEST(LtoTrack, ProgressCountsAsTheResultAndNamesTheGrid) {
  const LtoOptions opt;
  std::vector<LtoProgress> seen;
  const LtoResult r = solveLto(fsg(), defaultVehicle(), opt, [&](const LtoProgress& p) {
    seen.push_back(p);
    return true;
  });
  ASSERT_TRUE(r.solved()) << r.message;
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back().iteration, r.iterations);
  EXPECT_EQ(seen.back().grid, r.refinements + 1);
  EXPECT_EQ(seen.back().grid_nodes, r.nodes);
  EXPECT_EQ(seen.front().grid, 1);
  EXPECT_EQ(seen.front().iteration, 0);
  for (std::size_t k = 0; k < seen.size(); ++k) {
    const LtoProgress& p = seen[k];
    EXPECT_EQ(p.max_grids, 1 + opt.max_refinements);
    EXPECT_GE(p.grid, 0);
    EXPECT_LE(p.grid, p.max_grids);
    EXPECT_GT(p.grid_nodes, 0);
    if (k == 0) continue;
    const LtoProgress& before = seen[k - 1];
    if (p.solve_iteration == 0) {
      // A new solve starts from where the one before ended: its iterate 0 is no iteration.
      EXPECT_EQ(p.iteration, before.iteration) << "call " << k;
    } else {
      EXPECT_EQ(p.iteration, before.iteration + 1) << "call " << k;
      EXPECT_EQ(p.solve_iteration, before.solve_iteration + 1) << "call " << k;
      EXPECT_EQ(p.grid, before.grid) << "call " << k;
    }
    if (p.grid > before.grid) {
      EXPECT_GT(p.grid_nodes, before.grid_nodes) << "call " << k;
    }
  }
}

TEST(LtoTrack, ImpossibleCarIsReportedNotSolved) {
  // A car almost as wide as the track with hardly any steering cannot drive FSG's hairpins.
  VehicleParams p = defaultVehicle();
  p.steering_max = 0.02;
  LtoOptions opt;
  opt.nodes = 100;
  opt.max_iterations = 200;
  const LtoResult r = solveLto(fsg(), p, opt);
  EXPECT_FALSE(r.solved());
  EXPECT_FALSE(r.message.empty());
}

}  // namespace
}  // namespace pitwall
