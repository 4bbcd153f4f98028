#pragma once

#include <vector>

namespace pitwall {

// One lap as a function of the track's centre-line arc length s (the LTO's own independent
// variable), so two laps of the same track share the coordinate even though the lines driven
// have different lengths: a race line, or a lap the car drove (solver/analysis/driven_laps.hpp).
struct LapProfile {
  std::vector<double> s;     // centre-line arc length, strictly increasing, within [0, length]
  std::vector<double> time;  // time since the start line at s [s], strictly increasing
  std::vector<double> vx;    // longitudinal speed at s [m/s]
  double lap_time_s = 0.0;   // time of the whole loop, start line to start line
};

}  // namespace pitwall
