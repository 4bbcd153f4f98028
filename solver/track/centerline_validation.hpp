#pragma once

#include <string>
#include <vector>

#include "solver/track/track_source.hpp"

namespace pitwall {

// Checks of a raw centre line before it is smoothed (rules and codes in docs/tracks.md):
// too_few_points, not_finite, bad_width, implausible_units, duplicate_point, not_closed,
// self_intersecting. `lines` (may be empty) gives the file line of each point for the messages.
void validateCenterline(const std::vector<CenterlinePoint>& points, const std::vector<int>& lines);

// "point 12 (line 14) at (x, y)" for messages.
std::string describePoint(const std::vector<CenterlinePoint>& points, const std::vector<int>& lines,
                          std::size_t index);

// "(x, y)" with centimetre precision.
std::string formatPosition(double x, double y);

}  // namespace pitwall
