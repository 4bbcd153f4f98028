// The Hermite-Simpson interpolant (exported rows, refined grids' starts) against its definition:
// it passes through the collocated points and its slope there is the model's rate f = dx/ds,
// evaluated here with evaluateStage directly, on unequal intervals including the wrap-around.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "solver/lto/collocation_interpolant.hpp"
#include "solver/lto/lto_initial_guess.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall {
namespace {

LtoGrid unequalGrid() {
  const std::vector<double> node_s = {0.0, 0.5, 1.0, 1.25, 1.5, 2.0, 3.0, 3.5, 4.5, 5.5};
  return makeLtoGridAt(node_s, 6.0, LtoScheme::HermiteSimpson, [](double s) {
    return StageData{0.1 * std::sin(1.4 * s), 1.6, 1.4};
  });
}

std::vector<double> somePoint(const VehicleParams& p, const LtoGrid& grid) {
  std::vector<double> z = ltoInitialGuess(p, grid, 20.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (double& v : z) v += u(rng);
  return z;
}

TEST(CollocationInterpolant, PassesThroughEveryCollocationPoint) {
  const VehicleParams p = defaultVehicle();
  const LtoGrid grid = unequalGrid();
  const std::vector<double> z = somePoint(p, grid);
  const CollocationInterpolant line(p, grid, z);
  for (int k = 0; k < grid.intervalCount(); ++k) {
    const int p0 = 2 * k;
    const int p1 = (p0 + 2) % grid.pointCount();
    const double s0 = grid.s[p0];
    const double h = grid.interval_ds[k];
    for (auto [s, q] :
         {std::pair{s0, p0}, std::pair{s0 + 0.5 * h, p0 + 1}, std::pair{s0 + h, p1}}) {
      const PointVars v = line.at(k, s);
      for (int i = 0; i < kStageVars; ++i) {
        EXPECT_NEAR(v[i], z[q * kStageVars + i], 1e-12) << "interval " << k << " var " << i;
      }
    }
  }
}

TEST(CollocationInterpolant, SlopeAtEachPointIsTheModelsRate) {
  const VehicleParams p = defaultVehicle();
  const LtoGrid grid = unequalGrid();
  const std::vector<double> z = somePoint(p, grid);
  const CollocationInterpolant line(p, grid, z);
  const double eps = 1e-6;
  for (int k = 0; k < grid.intervalCount(); ++k) {
    const double s0 = grid.s[2 * k];
    const double h = grid.interval_ds[k];
    // Central differences inside the interval at the midpoint, one-sided at the ends.
    const struct {
      double s, lo, hi;
      int point;
    } probes[] = {{s0, s0, s0 + eps, 2 * k},
                  {s0 + 0.5 * h, s0 + 0.5 * h - eps, s0 + 0.5 * h + eps, 2 * k + 1},
                  {s0 + h, s0 + h - eps, s0 + h, (2 * k + 2) % grid.pointCount()}};
    for (const auto& pr : probes) {
      const PointVars a = line.at(k, pr.lo);
      const PointVars b = line.at(k, pr.hi);
      std::array<double, kStageVars> zp;
      for (int i = 0; i < kStageVars; ++i) zp[i] = z[pr.point * kStageVars + i];
      const auto f = evaluateStage(p, zp, grid.stages[pr.point]);
      for (int i = 0; i < State::kSize; ++i) {
        const double slope = (b[i] - a[i]) / (pr.hi - pr.lo);
        EXPECT_NEAR(slope, f.rate[i], 1e-4 * (1.0 + std::abs(f.rate[i])))
            << "interval " << k << " point " << pr.point << " state " << i;
      }
    }
  }
}

TEST(CollocationInterpolant, FindsTheIntervalOfAnyS) {
  const VehicleParams p = defaultVehicle();
  const LtoGrid grid = unequalGrid();
  const CollocationInterpolant line(p, grid, somePoint(p, grid));
  EXPECT_EQ(line.intervalAt(0.0), 0);
  EXPECT_EQ(line.intervalAt(1.1), 2);
  EXPECT_EQ(line.intervalAt(1.25), 3);
  EXPECT_EQ(line.intervalAt(5.9), grid.intervalCount() - 1);
}

}  // namespace
}  // namespace pitwall
