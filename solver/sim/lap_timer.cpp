#include "solver/sim/lap_timer.hpp"

#include <cmath>

namespace pitwall {

LapTimer::LapTimer(double track_length, double start_s, double start_time, double start_tolerance)
    : length_(track_length), lap_start_time_(start_time) {
  // The lap the start position lies in, with s = 0 at the line: offsets in (-L/2, L/2].
  const double lap_index = std::round(start_s / track_length);
  const double offset = start_s - lap_index * track_length;
  timing_ = std::abs(offset) <= start_tolerance;
  // At the line (even just behind it) the first timed crossing is one full lap ahead; elsewhere
  // it is the next line ahead of the car.
  if (timing_) {
    next_line_ = (lap_index + 1.0) * track_length;
  } else {
    next_line_ = (offset < 0.0 ? lap_index : lap_index + 1.0) * track_length;
  }
}

std::optional<double> LapTimer::update(double t0, double s0, double t1, double s1) {
  if (!(s1 >= next_line_)) return std::nullopt;
  const double fraction = s1 > s0 ? (next_line_ - s0) / (s1 - s0) : 1.0;
  const double crossing = t0 + fraction * (t1 - t0);
  next_line_ += length_;
  std::optional<double> lap;
  if (timing_) {
    lap = crossing - lap_start_time_;
    ++laps_;
  }
  timing_ = true;
  lap_start_time_ = crossing;
  return lap;
}

}  // namespace pitwall
