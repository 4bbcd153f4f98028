#pragma once

#include <vector>

namespace pitwall {

// A scalar function of arc length on a closed loop, stored on a uniform grid so that a lookup is
// O(1) and allocation-free (the MPC evaluates it inside its real-time step).
class PeriodicProfile {
 public:
  PeriodicProfile() = default;
  // Samples (s_i, value_i) in any order, s taken modulo `period`; resampled by periodic linear
  // interpolation on cells of about `spacing` metres. Throws std::invalid_argument when empty or
  // when period/spacing are not positive.
  PeriodicProfile(const std::vector<double>& s, const std::vector<double>& values, double period,
                  double spacing);

  // Linear interpolation between grid values; any real s (wraps).
  double operator()(double s) const;
  double period() const { return period_; }
  const std::vector<double>& gridValues() const { return values_; }

 private:
  double period_ = 0.0;
  double spacing_ = 0.0;
  std::vector<double> values_;
};

}  // namespace pitwall
