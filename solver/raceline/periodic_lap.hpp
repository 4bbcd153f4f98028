#pragma once

#include <vector>

#include "solver/raceline/lap_profile.hpp"

namespace pitwall {

// A lap on one loop of the centre-line s, extended by one point on either side so that
// interpolation wraps across the start line: the last point one lap earlier and the first one
// lap later. Times count from the start line (time(0) = 0, time(length) = the lap time).
// Throws std::invalid_argument naming `name` ("line A") and the point when the profile is not a
// lap of a track of this length.
class PeriodicLap {
 public:
  PeriodicLap(const LapProfile& lap, double length, const char* name);

  double time(double s) const { return interpolate(time_, s); }
  double vx(double s) const { return interpolate(vx_, s); }
  double lapTime() const { return lap_time_; }
  double length() const { return length_; }
  // The slowest point in [s0, s1] (0 <= s0 < s1 <= length): the lap's own points inside and
  // the interpolated ends. {s, vx}.
  std::pair<double, double> slowestBetween(double s0, double s1) const;

 private:
  double interpolate(const std::vector<double>& values, double s) const;

  std::vector<double> s_, time_, vx_;
  double lap_time_ = 0.0;
  double length_ = 0.0;
};

}  // namespace pitwall
