#pragma once

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "solver/track/track_source.hpp"

// Small synthetic centre lines for the track tests.
namespace pitwall::test {

// Counter-clockwise circle of radius `radius` starting at (radius, 0); `noise` is the standard
// deviation of Gaussian noise added to x and y (fixed seed, so the tests are repeatable).
inline std::vector<CenterlinePoint> circle(double radius, std::size_t count, double w_right,
                                           double w_left, double noise = 0.0) {
  std::mt19937 random(42);
  std::normal_distribution<double> gauss(0.0, noise > 0.0 ? noise : 1.0);
  std::vector<CenterlinePoint> points;
  for (std::size_t i = 0; i < count; ++i) {
    const double angle = 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(count);
    const double dx = noise > 0.0 ? gauss(random) : 0.0;
    const double dy = noise > 0.0 ? gauss(random) : 0.0;
    points.push_back(
        {radius * std::cos(angle) + dx, radius * std::sin(angle) + dy, w_right, w_left});
  }
  return points;
}

// Counter-clockwise stadium: two straights of `straight` metres joined by half circles of
// radius `radius`, sampled every `spacing` metres.
inline std::vector<CenterlinePoint> stadium(double straight, double radius, double spacing,
                                            double half_width) {
  const double length = 2.0 * straight + 2.0 * M_PI * radius;
  const auto count = static_cast<std::size_t>(std::lround(length / spacing));
  std::vector<CenterlinePoint> points;
  for (std::size_t i = 0; i < count; ++i) {
    double s = length * static_cast<double>(i) / static_cast<double>(count);
    double x = 0.0, y = 0.0;
    if (s < straight) {
      x = s;
      y = -radius;
    } else if ((s -= straight) < M_PI * radius) {
      x = straight + radius * std::sin(s / radius);
      y = -radius * std::cos(s / radius);
    } else if ((s -= M_PI * radius) < straight) {
      x = straight - s;
      y = radius;
    } else {
      s -= straight;
      x = -radius * std::sin(s / radius);
      y = radius * std::cos(s / radius);
    }
    points.push_back({x, y, half_width, half_width});
  }
  return points;
}

// TUM-style CSV text of the points.
inline std::string toCsv(const std::vector<CenterlinePoint>& points) {
  std::ostringstream text;
  text.precision(12);
  text << "# x_m,y_m,w_tr_right_m,w_tr_left_m\n";
  for (const CenterlinePoint& p : points)
    text << p.x << "," << p.y << "," << p.w_right << "," << p.w_left << "\n";
  return text.str();
}

}  // namespace pitwall::test
