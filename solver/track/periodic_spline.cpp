#include "solver/track/periodic_spline.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Sparse>

#include "solver/track/periodic_coordinate.hpp"

namespace pitwall {

PeriodicCubicSpline::PeriodicCubicSpline(std::vector<double> values, double spacing)
    : values_(std::move(values)), spacing_(spacing) {
  const std::size_t n = values_.size();
  if (n < 3 || !(spacing > 0.0)) throw std::invalid_argument("periodic spline needs 3 knots");
  period_ = spacing * static_cast<double>(n);
  // Continuity of the first derivative at every knot, wrapped: M[i-1] + 4 M[i] + M[i+1] = rhs.
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(n));
  const auto idx = [n](std::size_t i) { return static_cast<Eigen::Index>(i % n); };
  for (std::size_t i = 0; i < n; ++i) {
    entries.emplace_back(idx(i), idx(i + n - 1), 1.0);
    entries.emplace_back(idx(i), idx(i), 4.0);
    entries.emplace_back(idx(i), idx(i + 1), 1.0);
    rhs[idx(i)] = 6.0 * (values_[(i + 1) % n] - 2.0 * values_[i] + values_[(i + n - 1) % n]) /
                  (spacing * spacing);
  }
  Eigen::SparseMatrix<double> matrix(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  matrix.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(matrix);
  const Eigen::VectorXd second = solver.solve(rhs);
  second_.assign(second.data(), second.data() + n);
}

PeriodicCubicSpline::Sample PeriodicCubicSpline::evaluate(double t) const {
  const double u = wrapPeriodic(t, period_);
  const std::size_t n = values_.size();
  std::size_t i = static_cast<std::size_t>(u / spacing_);
  if (i >= n) i = n - 1;
  const std::size_t j = i + 1 == n ? 0 : i + 1;
  const double h = spacing_;
  const double tau = u - static_cast<double>(i) * h;
  const double m0 = second_[i], m1 = second_[j];
  const double slope = (values_[j] - values_[i]) / h - h * (2.0 * m0 + m1) / 6.0;
  const double cubic = (m1 - m0) / (6.0 * h);
  return {values_[i] + tau * (slope + tau * (0.5 * m0 + tau * cubic)),
          slope + tau * (m0 + 3.0 * tau * cubic), m0 + 6.0 * tau * cubic};
}

}  // namespace pitwall
