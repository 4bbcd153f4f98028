#pragma once

#include <cmath>

namespace pitwall {

// s wrapped into [0, period): the arc length of a closed path, from any real s.
inline double wrapPeriodic(double s, double period) {
  double u = std::fmod(s, period);
  if (u < 0.0) u += period;
  return u >= period ? 0.0 : u;
}

// An angle wrapped into [-pi, pi]: a heading difference, whatever turns lie between.
inline double wrapAngle(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

}  // namespace pitwall
