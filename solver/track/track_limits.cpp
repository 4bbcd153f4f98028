#include "solver/track/track_limits.hpp"

#include <cmath>
#include <cstdio>

#include "solver/track/track_error.hpp"

namespace pitwall {

void checkPointCount(const std::string& what, std::size_t count) {
  if (count > kMaxCenterlinePoints) {
    throw TrackError("too_many_points", what + " has " + std::to_string(count) +
                                            " points; at most " +
                                            std::to_string(kMaxCenterlinePoints) + " are accepted");
  }
}

void checkConeCount(const std::string& side, std::size_t count) {
  if (count > kMaxConesPerSide) {
    throw TrackError("too_many_cones", "the map has " + std::to_string(count) + " " + side +
                                           " cones; at most " + std::to_string(kMaxConesPerSide) +
                                           " a side are accepted");
  }
}

void checkConeCourseLength(const std::string& side, double length_m) {
  if (length_m > kMaxConeCourseLength) {
    char text[160];
    std::snprintf(text, sizeof text,
                  "the loop of the %s cones is %.4g m long; at most %.0f m are accepted for a "
                  "cone course (wrong units?)",
                  side.c_str(), length_m, kMaxConeCourseLength);
    throw TrackError("too_long", text);
  }
}

void checkCoordinate(const std::string& where, const Eigen::Vector2d& p, std::optional<int> line,
                     std::optional<int> index) {
  if (std::abs(p.x()) > kMaxCoordinate || std::abs(p.y()) > kMaxCoordinate) {
    char text[64];
    std::snprintf(text, sizeof text, "(%.4g, %.4g)", p.x(), p.y());
    throw TrackError("implausible_units",
                     where + " at " + text +
                         " is more than 1000 km from the origin; expected "
                         "metres in a local frame",
                     line, index);
  }
}

}  // namespace pitwall
