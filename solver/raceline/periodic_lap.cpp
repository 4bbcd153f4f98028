#include "solver/raceline/periodic_lap.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pitwall {

PeriodicLap::PeriodicLap(const LapProfile& lap, double length, const char* name)
    : lap_time_(lap.lap_time_s), length_(length) {
  const std::size_t n = lap.s.size();
  const std::string who = std::string("line ") + name;
  if (n < 2) throw std::invalid_argument(who + " has fewer than 2 points");
  if (lap.time.size() != n || lap.vx.size() != n) {
    throw std::invalid_argument(who + ": s, time and vx differ in length");
  }
  if (!(lap.lap_time_s > 0.0) || !std::isfinite(lap.lap_time_s)) {
    throw std::invalid_argument(who + ": lap time must be positive");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string at = who + " point " + std::to_string(i);
    if (!std::isfinite(lap.s[i]) || !std::isfinite(lap.time[i]) || !std::isfinite(lap.vx[i])) {
      throw std::invalid_argument(at + " is not finite");
    }
    if (lap.s[i] < 0.0 || lap.s[i] > length) {
      throw std::invalid_argument(at + ": s = " + std::to_string(lap.s[i]) +
                                  " m is outside the track's [0, " + std::to_string(length) +
                                  "] m (another track's line?)");
    }
    if (i > 0 && (lap.s[i] <= lap.s[i - 1] || lap.time[i] <= lap.time[i - 1])) {
      throw std::invalid_argument(at + ": s and time must increase along the lap");
    }
  }
  if (lap.time.back() - lap.time.front() >= lap.lap_time_s) {
    throw std::invalid_argument(who + ": its points span more time than its lap time");
  }
  s_.push_back(lap.s.back() - length);
  time_.push_back(lap.time.back() - lap.lap_time_s);
  vx_.push_back(lap.vx.back());
  s_.insert(s_.end(), lap.s.begin(), lap.s.end());
  time_.insert(time_.end(), lap.time.begin(), lap.time.end());
  vx_.insert(vx_.end(), lap.vx.begin(), lap.vx.end());
  s_.push_back(lap.s.front() + length);
  time_.push_back(lap.time.front() + lap.lap_time_s);
  vx_.push_back(lap.vx.front());
  // Times from the start line, whatever the first point's own time origin.
  const double t0 = time(0.0);
  for (double& t : time_) t -= t0;
}

double PeriodicLap::interpolate(const std::vector<double>& values, double s) const {
  const auto upper = std::upper_bound(s_.begin(), s_.end(), s);
  const std::size_t j =
      std::clamp<std::size_t>(static_cast<std::size_t>(upper - s_.begin()), 1, s_.size() - 1);
  const double w = (s - s_[j - 1]) / (s_[j] - s_[j - 1]);
  return values[j - 1] + w * (values[j] - values[j - 1]);
}

std::pair<double, double> PeriodicLap::slowestBetween(double s0, double s1) const {
  std::pair<double, double> slowest{s0, vx(s0)};
  if (vx(s1) < slowest.second) slowest = {s1, vx(s1)};
  const auto first = std::upper_bound(s_.begin(), s_.end(), s0);
  for (auto it = first; it != s_.end() && *it < s1; ++it) {
    const double v = vx_[static_cast<std::size_t>(it - s_.begin())];
    if (v < slowest.second) slowest = {*it, v};
  }
  return slowest;
}

}  // namespace pitwall
