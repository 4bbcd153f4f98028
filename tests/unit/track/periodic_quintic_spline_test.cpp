#include "solver/track/periodic_quintic_spline.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace pitwall {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<double> randomValues(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dist(-100.0, 100.0);
  std::vector<double> v(n);
  for (double& x : v) x = dist(rng);
  return v;
}

TEST(PeriodicQuinticSpline, InterpolatesTheKnotsOfShortAndLongLoops) {
  // 6 and 7 knots are shorter than the recursive filters' start-up sums, which must wrap.
  for (std::size_t n : {6u, 7u, 16u, 1001u}) {
    const std::vector<double> v = randomValues(n, static_cast<unsigned>(n));
    const PeriodicQuinticSpline spline(v, 0.7);
    EXPECT_DOUBLE_EQ(spline.period(), 0.7 * static_cast<double>(n));
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_NEAR(spline.value(0.7 * static_cast<double>(i)), v[i], 1e-10)
          << "n " << n << " i " << i;
      // and one period later or earlier: it wraps
      EXPECT_NEAR(spline.value(0.7 * static_cast<double>(i + n)), v[i], 1e-9);
      EXPECT_NEAR(spline.value(0.7 * (static_cast<double>(i) - static_cast<double>(n))), v[i],
                  1e-9);
    }
  }
}

TEST(PeriodicQuinticSpline, DerivativesMatchFiniteDifferencesOfTheValue) {
  const PeriodicQuinticSpline spline(randomValues(40, 3), 1.3);
  const double h = 1e-4;
  for (double t = -2.0; t < 60.0; t += 0.377) {
    const auto s = spline.evaluate(t);
    const auto a = spline.evaluate(t - h), b = spline.evaluate(t + h);
    EXPECT_NEAR(s.first, (b.value - a.value) / (2 * h), 1e-5 * (1 + std::abs(s.first))) << t;
    EXPECT_NEAR(s.second, (b.first - a.first) / (2 * h), 1e-5 * (1 + std::abs(s.second))) << t;
    EXPECT_NEAR(s.third, (b.second - a.second) / (2 * h), 1e-5 * (1 + std::abs(s.third))) << t;
  }
}

TEST(PeriodicQuinticSpline, ThirdDerivativeIsContinuousAcrossEveryKnot) {
  // The reason for a quintic: a cubic spline's third derivative jumps at each knot (by up to
  // several times its size on random data); a quintic's is C1.
  const double spacing = 0.9;
  const std::vector<double> v = randomValues(25, 11);
  const PeriodicQuinticSpline spline(v, spacing);
  const double eps = 1e-9;
  for (std::size_t i = 0; i <= v.size(); ++i) {
    const double t = spacing * static_cast<double>(i);
    const auto left = spline.evaluate(t - eps), right = spline.evaluate(t + eps);
    EXPECT_NEAR(left.third, right.third, 1e-4 * (1 + std::abs(left.third))) << "knot " << i;
    EXPECT_NEAR(left.second, right.second, 1e-6 * (1 + std::abs(left.second))) << "knot " << i;
  }
}

TEST(PeriodicQuinticSpline, ConvergesAtSixthOrderOnASmoothLoop) {
  // sin sampled at n knots over one period: the error falls by 2^6 per halving of the spacing.
  double previous = 0.0;
  for (std::size_t n : {16u, 32u, 64u}) {
    const double period = 10.0, spacing = period / static_cast<double>(n);
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i)
      v[i] = std::sin(2 * kPi * spacing * static_cast<double>(i) / period);
    const PeriodicQuinticSpline spline(v, spacing);
    double error = 0.0;
    for (double t = 0.0; t < period; t += 0.0137) {
      error = std::max(error, std::abs(spline.value(t) - std::sin(2 * kPi * t / period)));
    }
    if (previous > 0.0) {
      EXPECT_GT(previous / error, 40.0) << n;  // ideal 64
    }
    previous = error;
  }
  EXPECT_LT(previous, 1e-8);
}

TEST(PeriodicQuinticSpline, RejectsTooFewKnotsAndABadSpacing) {
  EXPECT_THROW(PeriodicQuinticSpline(std::vector<double>(5, 1.0), 1.0), std::invalid_argument);
  EXPECT_THROW(PeriodicQuinticSpline(std::vector<double>(8, 1.0), 0.0), std::invalid_argument);
  EXPECT_THROW(PeriodicQuinticSpline(std::vector<double>(8, 1.0), std::nan("")),
               std::invalid_argument);
}

}  // namespace
}  // namespace pitwall
