#include "solver/raceline/race_line_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pitwall {

namespace {

// A lap on one loop of s, extended by one point on either side so that interpolation wraps
// across the start line: the last point one lap earlier and the first one lap later.
class PeriodicLap {
 public:
  PeriodicLap(const LapProfile& lap, double length, const char* name) {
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

  double time(double s) const { return interpolate(time_, s); }
  double vx(double s) const { return interpolate(vx_, s); }

 private:
  double interpolate(const std::vector<double>& values, double s) const {
    const auto upper = std::upper_bound(s_.begin(), s_.end(), s);
    const std::size_t j =
        std::clamp<std::size_t>(static_cast<std::size_t>(upper - s_.begin()), 1, s_.size() - 1);
    const double w = (s - s_[j - 1]) / (s_[j] - s_[j - 1]);
    return values[j - 1] + w * (values[j] - values[j - 1]);
  }

  std::vector<double> s_, time_, vx_;
};

}  // namespace

RaceLineComparison compareRaceLines(const LapProfile& a, const LapProfile& b, double track_length_m,
                                    const ComparisonGrid& grid) {
  if (!(track_length_m > 0.0) || !std::isfinite(track_length_m)) {
    throw std::invalid_argument("track length must be positive");
  }
  if (grid.samples < 2 || grid.samples > 20000) {
    throw std::invalid_argument("samples must be from 2 to 20000");
  }
  if (grid.sectors < 1 || grid.sectors > 1000) {
    throw std::invalid_argument("sectors must be from 1 to 1000");
  }
  const PeriodicLap lap_a(a, track_length_m, "A");
  const PeriodicLap lap_b(b, track_length_m, "B");

  RaceLineComparison c;
  c.lap_time_a_s = a.lap_time_s;
  c.lap_time_b_s = b.lap_time_s;
  c.delta_s = b.lap_time_s - a.lap_time_s;
  for (int k = 0; k < grid.samples; ++k) {
    const double s = track_length_m * k / (grid.samples - 1);
    c.s.push_back(s);
    c.vx_a.push_back(lap_a.vx(s));
    c.vx_b.push_back(lap_b.vx(s));
    c.delta_t.push_back(lap_b.time(s) - lap_a.time(s));
  }
  // The grid's ends are exact: the lap starts at 0 and ends with the whole lap times.
  c.delta_t.front() = 0.0;
  c.delta_t.back() = c.delta_s;

  for (int k = 0; k < grid.sectors; ++k) {
    SectorDelta d;
    d.index = k;
    d.s_start_m = track_length_m * k / grid.sectors;
    d.s_end_m = track_length_m * (k + 1) / grid.sectors;
    const double end_a = k + 1 == grid.sectors ? a.lap_time_s : lap_a.time(d.s_end_m);
    const double end_b = k + 1 == grid.sectors ? b.lap_time_s : lap_b.time(d.s_end_m);
    d.time_a_s = end_a - (k == 0 ? 0.0 : lap_a.time(d.s_start_m));
    d.time_b_s = end_b - (k == 0 ? 0.0 : lap_b.time(d.s_start_m));
    d.delta_s = d.time_b_s - d.time_a_s;
    c.sectors.push_back(d);
  }
  c.largest = c.sectors;
  std::stable_sort(c.largest.begin(), c.largest.end(),
                   [](const SectorDelta& x, const SectorDelta& y) {
                     return std::abs(x.delta_s) > std::abs(y.delta_s);
                   });
  c.largest.resize(std::min<std::size_t>(3, c.largest.size()));
  return c;
}

}  // namespace pitwall
