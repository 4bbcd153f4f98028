#include "solver/track/periodic_quintic_spline.hpp"

#include <cmath>
#include <stdexcept>

#include "solver/track/periodic_coordinate.hpp"

namespace pitwall {
namespace {

// Segment polynomials of the uniform quintic B-spline, times 120, ascending powers of the local
// coordinate u in [0, 1): row r is the basis function of the coefficient r - 2 knots from the
// segment's left knot (r = 0 is two knots left of it). At u = 0 they are 1, 26, 66, 26, 1, 0.
constexpr double kBasis[6][6] = {
    {1, -5, 10, -10, 5, -1},     // c[i-2]
    {26, -50, 20, 20, -20, 5},   // c[i-1]
    {66, 0, -60, 0, 30, -10},    // c[i]
    {26, 50, 20, -20, -20, 10},  // c[i+1]
    {1, 5, 10, 10, 5, -5},       // c[i+2]
    {0, 0, 0, 0, 0, 1},          // c[i+3]
};

// Poles of the inverse of the interpolation filter (z^-2 + 26 z^-1 + 66 + 26 z + z^2) / 120
// (Unser, Aldroubi and Eden, 1991). It equals (1 / (120 p1 p2)) prod_p (1 - p/z)(1 - p z).
constexpr double kPoles[2] = {-0.43057534709997379185, -0.04309628820326465382};

// One pole's causal and anti-causal passes over a periodic sequence, in place.
void applyPole(std::vector<double>& c, double pole) {
  const std::size_t n = c.size();
  // Terms until pole^k is below 1e-18 of the first (wraps round short sequences, as it must).
  const int terms = static_cast<int>(std::ceil(std::log(1e-18) / std::log(std::abs(pole)))) + 1;
  double start = 0.0, power = 1.0;
  for (int k = 0; k < terms; ++k) {
    start += power * c[(n - static_cast<std::size_t>(k) % n) % n];
    power *= pole;
  }
  c[0] = start;
  for (std::size_t i = 1; i < n; ++i) c[i] += pole * c[i - 1];
  double end = 0.0;
  power = 1.0;
  for (int k = 0; k < terms; ++k) {
    end += power * c[(n - 1 + static_cast<std::size_t>(k)) % n];
    power *= pole;
  }
  c[n - 1] = end;
  for (std::size_t i = n - 1; i-- > 0;) c[i] += pole * c[i + 1];
}

}  // namespace

PeriodicQuinticSpline::PeriodicQuinticSpline(const std::vector<double>& values, double spacing)
    : coefficients_(values), spacing_(spacing) {
  const std::size_t n = values.size();
  if (n < 6 || !(spacing > 0.0)) {
    throw std::invalid_argument("periodic quintic spline needs 6 knots and a positive spacing");
  }
  period_ = spacing * static_cast<double>(n);
  const double gain = 120.0 * kPoles[0] * kPoles[1];
  for (double& c : coefficients_) c *= gain;
  for (double pole : kPoles) applyPole(coefficients_, pole);
}

PeriodicQuinticSpline::Sample PeriodicQuinticSpline::evaluate(double t) const {
  const double x = wrapPeriodic(t, period_);
  const std::size_t n = coefficients_.size();
  std::size_t i = static_cast<std::size_t>(x / spacing_);
  if (i >= n) i = n - 1;
  const double u = x / spacing_ - static_cast<double>(i);
  // The polynomial of this segment, sum_r c[i - 2 + r] * basis_r(u), in powers of u.
  double poly[6] = {0, 0, 0, 0, 0, 0};
  for (int r = 0; r < 6; ++r) {
    const double c = coefficients_[(i + n - 2 + static_cast<std::size_t>(r)) % n];
    for (int p = 0; p < 6; ++p) poly[p] += c * kBasis[r][p];
  }
  double v = poly[5], d1 = 5.0 * poly[5], d2 = 20.0 * poly[5], d3 = 60.0 * poly[5];
  for (int p = 4; p >= 0; --p) v = v * u + poly[p];
  for (int p = 4; p >= 1; --p) d1 = d1 * u + p * poly[p];
  for (int p = 4; p >= 2; --p) d2 = d2 * u + p * (p - 1) * poly[p];
  for (int p = 4; p >= 3; --p) d3 = d3 * u + p * (p - 1) * (p - 2) * poly[p];
  const double h = spacing_;
  constexpr double kScale = 1.0 / 120.0;
  return {kScale * v, kScale * d1 / h, kScale * d2 / (h * h), kScale * d3 / (h * h * h)};
}

}  // namespace pitwall
