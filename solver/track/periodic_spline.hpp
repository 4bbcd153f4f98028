#pragma once

#include <cstddef>
#include <vector>

namespace pitwall {

// Interpolating cubic spline through values at uniformly spaced knots t_i = i*spacing of a
// periodic function with period n*spacing: C2 everywhere, also across the period boundary.
// Evaluation is O(1) and allocation-free.
class PeriodicCubicSpline {
 public:
  struct Sample {
    double value;
    double first;   // d/dt
    double second;  // d2/dt2
  };

  PeriodicCubicSpline() = default;
  PeriodicCubicSpline(std::vector<double> values, double spacing);

  Sample evaluate(double t) const;
  double value(double t) const { return evaluate(t).value; }
  double period() const { return period_; }
  double spacing() const { return spacing_; }

 private:
  std::vector<double> values_;
  std::vector<double> second_;  // second derivative at the knots
  double spacing_ = 1.0;
  double period_ = 0.0;
};

}  // namespace pitwall
