// Multipliers carried onto a refined grid (the refined NLP's warm start) against densities
// known in closed form: a bound or inequality multiplier is w_p times a density, a Simpson
// defect's multiplier is the costate itself, a midpoint defect's is Delta s times a density.
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "solver/lto/multiplier_resampling.hpp"

namespace pitwall {
namespace {

constexpr double kLength = 6.0;
// The car model's rows per point (4 track, 4 wheels' friction), the larger of the two models.
constexpr int kInequalities = kMaxStageInequalities;
constexpr int kRows = 2 * State::kSize + 2 * kInequalities;  // Hermite-Simpson interval

LtoGrid gridAt(const std::vector<double>& node_s) {
  return makeLtoGridAt(node_s, kLength, LtoScheme::HermiteSimpson, [](double s) {
    return StageData{0.1 * std::sin(s), 1.6, 1.4};
  });
}

LtoGrid unequalGrid() {
  return gridAt({0.0, 0.5, 1.0, 1.25, 1.5, 2.0, 3.0, 3.5, 4.5, 5.5});
}

// Every interval cut in two, and the last one in three (an unequal refinement across the wrap).
LtoGrid refined(const LtoGrid& g) {
  std::vector<double> node_s;
  for (int k = 0; k < g.intervalCount(); ++k) {
    const int pieces = k + 1 == g.intervalCount() ? 3 : 2;
    for (int j = 0; j < pieces; ++j) node_s.push_back(g.s[2 * k] + g.interval_ds[k] * j / pieces);
  }
  return gridAt(node_s);
}

// Multipliers of a grid from density functions of s (one per kind; i shifts them per row).
template <typename F>
LtoMultipliers fromDensities(const LtoGrid& g, F density) {
  LtoMultipliers m;
  m.z_lower.resize(static_cast<std::size_t>(g.pointCount()) * kStageVars);
  m.z_upper.resize(m.z_lower.size());
  m.lambda.resize(static_cast<std::size_t>(g.intervalCount()) * kRows);
  for (int p = 0; p < g.pointCount(); ++p) {
    for (int i = 0; i < kStageVars; ++i) {
      m.z_lower[p * kStageVars + i] = g.time_weight[p] * density(g.s[p], i);
      m.z_upper[p * kStageVars + i] = g.time_weight[p] * density(g.s[p], 10 + i);
    }
  }
  for (int k = 0; k < g.intervalCount(); ++k) {
    const double s0 = g.s[2 * k];
    const double h = g.interval_ds[k];
    double* lk = m.lambda.data() + static_cast<std::size_t>(k) * kRows;
    for (int i = 0; i < State::kSize; ++i) {
      lk[i] = h * density(s0 + 0.5 * h, 20 + i);       // midpoint rows
      lk[State::kSize + i] = density(s0 + h, 30 + i);  // Simpson rows: the costate at s_k+1
    }
    for (int j = 0; j < 2; ++j) {
      for (int i = 0; i < kInequalities; ++i) {
        lk[2 * State::kSize + j * kInequalities + i] =
            g.time_weight[2 * k + j] * density(g.s[2 * k + j], 40 + i);
      }
    }
  }
  return m;
}

void expectNear(const LtoMultipliers& a, const LtoMultipliers& b, double tol) {
  ASSERT_EQ(a.z_lower.size(), b.z_lower.size());
  ASSERT_EQ(a.lambda.size(), b.lambda.size());
  for (std::size_t i = 0; i < a.z_lower.size(); ++i) {
    EXPECT_NEAR(a.z_lower[i], b.z_lower[i], tol) << "z_lower " << i;
    EXPECT_NEAR(a.z_upper[i], b.z_upper[i], tol) << "z_upper " << i;
  }
  for (std::size_t i = 0; i < a.lambda.size(); ++i) {
    EXPECT_NEAR(a.lambda[i], b.lambda[i], tol) << "row " << i << " of interval " << i / kRows;
  }
}

TEST(MultiplierResampling, ConstantDensitiesCarryOverExactly) {
  const LtoGrid coarse = unequalGrid();
  const LtoGrid fine = refined(coarse);
  auto constant = [](double, int kind) { return 1.0 + 0.37 * kind; };
  expectNear(resampleMultipliers(coarse, fromDensities(coarse, constant), fine, kInequalities),
             fromDensities(fine, constant), 1e-12);
}

TEST(MultiplierResampling, SmoothDensitiesCarryOverToInterpolationAccuracy) {
  std::vector<double> node_s;
  for (int k = 0; k < 40; ++k) node_s.push_back(kLength * (k + 0.3 * std::sin(k)) / 40.0);
  const LtoGrid coarse = gridAt(node_s);
  const LtoGrid fine = refined(coarse);
  const double w = 2.0 * M_PI / kLength;
  auto smooth = [w](double s, int kind) { return 2.0 + std::sin(w * s + 0.1 * kind); };
  // Linear interpolation between samples at most 0.25 m apart: |f''| h^2 / 8 <= 0.0086.
  expectNear(resampleMultipliers(coarse, fromDensities(coarse, smooth), fine, kInequalities),
             fromDensities(fine, smooth), 0.01);
}

TEST(MultiplierResampling, TheSameGridGetsItsOwnMultipliersBack) {
  const LtoGrid grid = unequalGrid();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  LtoMultipliers m = fromDensities(grid, [](double, int) { return 0.0; });
  for (auto* v : {&m.z_lower, &m.z_upper, &m.lambda}) {
    for (double& x : *v) x = u(rng);
  }
  expectNear(resampleMultipliers(grid, m, grid, kInequalities), m, 1e-12);
}

TEST(MultiplierResampling, RefusesMultipliersOfAnotherGrid) {
  const LtoGrid coarse = unequalGrid();
  const LtoGrid fine = refined(coarse);
  const LtoMultipliers m = fromDensities(fine, [](double, int) { return 1.0; });
  EXPECT_THROW(resampleMultipliers(coarse, m, fine, kInequalities), std::invalid_argument);
  // The same multipliers read with the paper model's 6 rows per point do not fit either.
  const LtoMultipliers own = fromDensities(coarse, [](double, int) { return 1.0; });
  EXPECT_THROW(resampleMultipliers(coarse, own, fine, kTrackConstraints + kFrictionConstraints),
               std::invalid_argument);
  EXPECT_THROW(resampleMultipliers(coarse, own, fine, kMaxStageInequalities + 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace pitwall
