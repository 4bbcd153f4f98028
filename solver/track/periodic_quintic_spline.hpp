#pragma once

#include <cstddef>
#include <vector>

namespace pitwall {

// Interpolating quintic spline through values at uniformly spaced knots t_i = i*spacing of a
// periodic function with period n*spacing: C4 everywhere, also across the period boundary.
//
// The track's centre line uses it because a race line far to the inside of a corner turns the
// centre line's dkappa/ds into its own curvature: a cubic spline's dkappa/ds jumps at every
// knot, and with the line at n kappa = 0.75 (Austin's hairpin, s = 5361 m) those jumps bent the
// exported x, y by 52% of the grip more than the model's states did. A quintic's dkappa/ds and
// d2kappa/ds2 are continuous.
//
// Evaluation is O(1) and allocation-free; construction is O(n) (two periodic recursive filters).
class PeriodicQuinticSpline {
 public:
  struct Sample {
    double value;
    double first;   // d/dt
    double second;  // d2/dt2
    double third;   // d3/dt3
  };

  PeriodicQuinticSpline() = default;
  PeriodicQuinticSpline(const std::vector<double>& values, double spacing);

  Sample evaluate(double t) const;
  double value(double t) const { return evaluate(t).value; }
  double period() const { return period_; }
  double spacing() const { return spacing_; }

 private:
  std::vector<double> coefficients_;  // B-spline coefficients, one per knot
  double spacing_ = 1.0;
  double period_ = 0.0;
};

}  // namespace pitwall
