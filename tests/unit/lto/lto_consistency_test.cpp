// Is the exported race line the trajectory the model drove? Checked here from the exported text
// alone, with this file's own parser and three-point circles, not with the solver's figures:
// on the default scheme v^2 kappa of the file's x, y stays within the car's grip (1.05 lambda D g)
// and within 2% of the model's normal acceleration; the paper's Euler does not, and the solver's
// own consistency figure sees the same. Also: the default grid's lap time is converged.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "solver/lto/lto_solver.hpp"
#include "solver/lto/race_line_export.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_source.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "tests/unit/raceline/fsg_race_line.hpp"

namespace pitwall {
namespace {

const Track& fsg() {
  return test::fsgTrack();
}

LtoResult solveFsg(LtoScheme scheme, int nodes, bool refine = true,
                   const VehicleParams& vehicle = defaultVehicle()) {
  LtoOptions opt;
  opt.scheme = scheme;
  opt.nodes = nodes;
  opt.refine = refine;
  return solveLto(fsg(), vehicle, opt);
}

// The paper plans to the track edges themselves: no edge margin.
VehicleParams papersCar() {
  VehicleParams v = defaultVehicle();
  v.edge_margin = 0.0;
  return v;
}

const LtoResult& defaultSolution() {
  static const LtoResult r =
      solveFsg(LtoScheme::HermiteSimpson, defaultLtoNodes(fsg(), LtoScheme::HermiteSimpson));
  return r;
}

double gripOfDefaultCar() {
  const VehicleParams p = defaultVehicle();
  return p.ellipse_scale * std::min(std::abs(p.tire_front.D), std::abs(p.tire_rear.D)) * p.gravity;
}

// Rows of a delimited export, '#' lines skipped.
std::vector<std::vector<double>> parseRows(const std::string& text, char separator) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || std::isalpha(static_cast<unsigned char>(line[0])))
      continue;
    std::vector<double> row;
    std::istringstream fields(line);
    std::string f;
    while (std::getline(fields, f, separator)) row.push_back(std::stod(f));
    rows.push_back(row);
  }
  return rows;
}

double circleCurvature(const std::vector<double>& a, const std::vector<double>& b,
                       const std::vector<double>& c, int x, int y) {
  const double abx = b[x] - a[x], aby = b[y] - a[y], bcx = c[x] - b[x], bcy = c[y] - b[y];
  const double cross = abx * bcy - aby * bcx;
  return 2.0 * std::abs(cross) /
         (std::hypot(abx, aby) * std::hypot(bcx, bcy) * std::hypot(c[x] - a[x], c[y] - a[y]));
}

// Largest v_x^2 kappa of a TUM file's rows (s; x; y; psi; kappa; vx; ax), last row = first.
double maxTumPathAccel(const LtoResult& r) {
  std::ostringstream out;
  writeTumRaceLine(out, r);
  const auto rows = parseRows(out.str(), ';');
  const std::size_t n = rows.size() - 1;  // without the repeated first row
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double kappa = circleCurvature(rows[(i + n - 1) % n], rows[i], rows[(i + 1) % n], 1, 2);
    worst = std::max(worst, rows[i][5] * rows[i][5] * kappa);
  }
  return worst;
}

// Largest (v^2 kappa_xy - |a_n|) / grip from the full CSV's x, y, vx, vy, ax, ay columns.
double maxCsvExcess(const LtoResult& r) {
  std::ostringstream out;
  writeFullCsvRaceLine(out, r);
  const auto rows = parseRows(out.str(), ',');
  enum { kVx = 3, kVy = 4, kX = 11, kY = 12, kAx = 16, kAy = 17 };
  const std::size_t n = rows.size();
  double worst = -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& row = rows[i];
    const double kappa = circleCurvature(rows[(i + n - 1) % n], row, rows[(i + 1) % n], kX, kY);
    const double v = std::hypot(row[kVx], row[kVy]);
    const double a_n = (row[kVx] * row[kAy] - row[kVy] * row[kAx]) / v;
    worst = std::max(worst, (v * v * kappa - std::abs(a_n)) / gripOfDefaultCar());
  }
  return worst;
}

TEST(LtoConsistency, DefaultLineStaysWithinTheCarsGripAsTheFileDescribesIt) {
  const LtoResult& r = defaultSolution();
  ASSERT_TRUE(r.solved()) << r.message;
  EXPECT_LE(maxTumPathAccel(r), 1.05 * gripOfDefaultCar());
  EXPECT_LE(maxCsvExcess(r), 0.02);
  // The solver's own figure agrees with the recomputation from the file.
  EXPECT_NEAR(r.max_path_accel_excess, maxCsvExcess(r), 1e-4);
  EXPECT_LE(r.max_path_accel_mps2, 1.05 * r.grip_accel_mps2);
}

// The autoX_Vaudoise_Sponso centre line turns from one corner into the next with the steering
// rate at its limit: the model's curvature changes sign within ~20 cm near s = 33.8 m. Rows
// 0.5 m apart averaged that kink, and the file bent 6.3% of the grip more than the model did
// there, however fine the mesh; the export now samples the lap closer when its rows say so.
TEST(LtoConsistency, LineThroughAQuickSteeringReversalIsSampledCloseEnough) {
  const Track track =
      Track::fromSource(loadTrackFile(std::string(PITWALL_DATA_DIR) +
                                      "/tracks/epfl_track_database/autoX_Vaudoise_Sponso/"
                                      "autoX_Vaudoise_Sponso_center_line.csv"));
  LtoOptions options;  // the default grid, as `pitwall lto` solves it
  options.nodes = defaultLtoNodes(track, LtoScheme::HermiteSimpson);
  const LtoResult r = solveLto(track, defaultVehicle(), options);
  ASSERT_TRUE(r.solved()) << r.message;
  EXPECT_LE(maxCsvExcess(r), 0.02);
  EXPECT_LE(maxTumPathAccel(r), 1.05 * gripOfDefaultCar());
  EXPECT_NEAR(r.max_path_accel_excess, maxCsvExcess(r), 1e-4);
  // Closer than 0.5 m: 0.5 m rows give this line an excess of 0.06.
  EXPECT_GT(r.points.size(), 2 * static_cast<std::size_t>(r.track_length_m / 0.5));
}

TEST(LtoConsistency, PaperEulerLineAsksForMoreGripThanTheCarHasAndTheFigureSaysSo) {
  const LtoResult r = solveFsg(LtoScheme::Euler, 1000, true, papersCar());
  ASSERT_TRUE(r.solved()) << r.message;
  EXPECT_EQ(r.points.size(), 1001u);  // the nodes themselves, as in the paper
  EXPECT_GT(maxTumPathAccel(r), 1.15 * gripOfDefaultCar());
  EXPECT_GT(maxCsvExcess(r), 0.15);
  EXPECT_NEAR(r.max_path_accel_excess, maxCsvExcess(r), 1e-4);
  // The paper's set-up reproduces: N = 1000 on FSG, the track edges as bounds, 19.300 s
  // (docs/lto.md).
  EXPECT_NEAR(r.lap_time_s, 19.300, 0.005);
}

TEST(LtoConsistency, RefinementRepairsACoarseGrid) {
  const LtoResult coarse = solveFsg(LtoScheme::HermiteSimpson, 102, false);
  ASSERT_TRUE(coarse.status == LtoStatus::Solved || coarse.status == LtoStatus::Failed)
      << coarse.message;
  EXPECT_GT(coarse.max_path_accel_excess, 0.05);
  const LtoResult refined = solveFsg(LtoScheme::HermiteSimpson, 102, true);
  ASSERT_TRUE(refined.solved()) << refined.message;
  EXPECT_GT(refined.refinements, 0);
  EXPECT_GT(refined.nodes, 102);
  EXPECT_LT(refined.ds_min_m, refined.ds_max_m);
  EXPECT_LE(refined.max_path_accel_excess, 0.02);
}

TEST(LtoConsistency, DefaultGridLapTimeIsWithinATenthOfAPercentOfFourTimesTheNodes) {
  const LtoResult& r = defaultSolution();
  ASSERT_TRUE(r.solved()) << r.message;
  const LtoResult fine = solveFsg(LtoScheme::HermiteSimpson,
                                  4 * (defaultLtoNodes(fsg(), LtoScheme::HermiteSimpson) + 1) - 1);
  ASSERT_TRUE(fine.solved()) << fine.message;
  EXPECT_NEAR(r.lap_time_s, fine.lap_time_s, 1e-3 * fine.lap_time_s);
}

}  // namespace
}  // namespace pitwall
