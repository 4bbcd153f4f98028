#include "solver/lto/collocation_interpolant.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/LU>

namespace pitwall {
namespace {

// Weights on [0, 1] of the quintic through (value, slope) at t = 0, 1/2 and 1, in the order
// x0, x0', xm, xm', x1, x1' (slopes per unit t).
std::array<double, 6> quinticWeights(double t) {
  static const Eigen::Matrix<double, 6, 6> inverse = [] {
    Eigen::Matrix<double, 6, 6> conditions;
    const double at[3] = {0.0, 0.5, 1.0};
    for (int c = 0; c < 3; ++c) {
      for (int j = 0; j < 6; ++j) {
        conditions(2 * c, j) = std::pow(at[c], j);
        conditions(2 * c + 1, j) = j == 0 ? 0.0 : j * std::pow(at[c], j - 1);
      }
    }
    return Eigen::Matrix<double, 6, 6>(conditions.inverse());
  }();
  Eigen::Matrix<double, 1, 6> powers;
  for (int j = 0; j < 6; ++j) powers[j] = std::pow(t, j);
  const Eigen::Matrix<double, 1, 6> w = powers * inverse;
  return {w[0], w[1], w[2], w[3], w[4], w[5]};
}

// Integral over [0, t] of the quadratic through (0, a), (1/2, b), (1, c).
double quadraticIntegral(double a, double b, double c, double t) {
  return a * t + 0.5 * t * t * (-3 * a + 4 * b - c) + t * t * t / 3.0 * (2 * a - 4 * b + 2 * c);
}

}  // namespace

CollocationInterpolant::CollocationInterpolant(const VehicleParams& vehicle, const LtoGrid& grid,
                                               const std::vector<double>& z)
    : grid_(grid),
      vars_(grid.pointCount()),
      rate_(grid.pointCount()),
      time_rate_(grid.pointCount()) {
  for (int p = 0; p < grid.pointCount(); ++p) {
    for (int i = 0; i < kStageVars; ++i) {
      vars_[p][i] = z[static_cast<std::size_t>(p) * kStageVars + i];
    }
    const auto o = evaluateStage(vehicle, vars_[p], grid.stages[p]);
    for (int i = 0; i < State::kSize; ++i) rate_[p][i] = o.rate[i];
    time_rate_[p] = o.time_rate;
  }
}

int CollocationInterpolant::intervalAt(double s) const {
  const int ppi = grid_.points_per_interval;
  int lo = 0;
  int hi = grid_.intervalCount() - 1;
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (grid_.s[static_cast<std::size_t>(mid) * ppi] <= s) {
      lo = mid;
    } else {
      hi = mid - 1;
    }
  }
  return lo;
}

PointVars CollocationInterpolant::at(double s) const {
  return at(intervalAt(s), s);
}

PointVars CollocationInterpolant::at(int k, double s) const {
  const int ppi = grid_.points_per_interval;
  const int p0 = k * ppi;
  const PointVars& z0 = vars_[p0];
  const double h = grid_.interval_ds[k];
  const double t = std::clamp((s - grid_.s[p0]) / h, 0.0, 1.0);
  if (ppi == 1 || t == 0.0) return z0;
  const int pm = p0 + 1;
  const int p1 = (p0 + ppi) % grid_.pointCount();
  const PointVars& zm = vars_[pm];
  const PointVars& z1 = vars_[p1];
  PointVars zs;
  const std::array<double, 6> w = quinticWeights(t);
  for (int i = 0; i < State::kSize; ++i) {
    zs[i] = w[0] * z0[i] + w[2] * zm[i] + w[4] * z1[i] +
            h * (w[1] * rate_[p0][i] + w[3] * rate_[pm][i] + w[5] * rate_[p1][i]);
  }
  for (int i = State::kSize; i < kStageVars; ++i) {
    const double a = z0[i], b = zm[i], c = z1[i];
    zs[i] = a + t * (-3 * a + 4 * b - c) + t * t * (2 * a - 4 * b + 2 * c);
  }
  return zs;
}

double CollocationInterpolant::timeWithin(int k, double s) const {
  const int ppi = grid_.points_per_interval;
  const int p0 = k * ppi;
  if (ppi == 1) return 0.0;
  const double h = grid_.interval_ds[k];
  const double t = std::clamp((s - grid_.s[p0]) / h, 0.0, 1.0);
  const int p1 = (p0 + ppi) % grid_.pointCount();
  return h * quadraticIntegral(time_rate_[p0], time_rate_[p0 + 1], time_rate_[p1], t);
}

}  // namespace pitwall
