#include "solver/track/centerline_validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "solver/track/closed_polyline.hpp"
#include "solver/track/loop_crossing.hpp"
#include "solver/track/track_error.hpp"
#include "solver/track/track_limits.hpp"

namespace pitwall {
namespace {

constexpr std::size_t kMinPoints = 10;
constexpr double kDuplicateDistance = 1e-6;  // [m]
constexpr double kMinLength = 20.0;          // [m] smaller than any real circuit
constexpr double kMaxLength = 50000.0;       // [m] larger than any real circuit
constexpr double kMaxWidth = 100.0;          // [m] per side

std::string number(double value, const char* format = "%.2f") {
  char text[48];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::optional<int> lineOf(const std::vector<int>& lines, std::size_t index) {
  if (index < lines.size()) return lines[index];
  return std::nullopt;
}

TrackError pointError(const std::string& code, const std::vector<CenterlinePoint>& points,
                      const std::vector<int>& lines, std::size_t index, const std::string& what) {
  return TrackError(code, describePoint(points, lines, index) + ": " + what, lineOf(lines, index),
                    static_cast<int>(index));
}

}  // namespace

std::string formatPosition(double x, double y) {
  return "(" + number(x) + ", " + number(y) + ")";
}

std::string describePoint(const std::vector<CenterlinePoint>& points, const std::vector<int>& lines,
                          std::size_t index) {
  std::string text = "point " + std::to_string(index);
  if (const auto line = lineOf(lines, index)) text += " (line " + std::to_string(*line) + ")";
  const CenterlinePoint& p = points[index];
  if (std::isfinite(p.x) && std::isfinite(p.y)) text += " at " + formatPosition(p.x, p.y);
  return text;
}

void validateCenterline(const std::vector<CenterlinePoint>& points, const std::vector<int>& lines) {
  const std::size_t n = points.size();
  if (n < kMinPoints) {
    throw TrackError("too_few_points", "the centre line has " + std::to_string(n) +
                                           " points; at least " + std::to_string(kMinPoints) +
                                           " are needed");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const CenterlinePoint& p = points[i];
    const char* bad = !std::isfinite(p.x)         ? "x"
                      : !std::isfinite(p.y)       ? "y"
                      : !std::isfinite(p.w_right) ? "right width"
                      : !std::isfinite(p.w_left)  ? "left width"
                                                  : nullptr;
    if (bad)
      throw pointError("not_finite", points, lines, i, std::string(bad) + " is NaN or infinite");
  }
  checkPointCount("the centre line", n);
  for (std::size_t i = 0; i < n; ++i) {
    checkCoordinate(describePoint(points, lines, i), {points[i].x, points[i].y}, lineOf(lines, i),
                    static_cast<int>(i));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const CenterlinePoint& p = points[i];
    if (!(p.w_right > 0.0) || !(p.w_left > 0.0)) {
      throw pointError("bad_width", points, lines, i,
                       "widths must be positive, got right " + number(p.w_right) + " m, left " +
                           number(p.w_left) + " m");
    }
    if (p.w_right > kMaxWidth || p.w_left > kMaxWidth) {
      throw pointError("implausible_units", points, lines, i,
                       "half-width " + number(std::max(p.w_right, p.w_left)) +
                           " m is over 100 m; looks like wrong units, expected metres");
    }
  }
  Loop loop;
  for (const CenterlinePoint& p : points) loop.emplace_back(p.x, p.y);
  std::vector<double> spacing(n);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    spacing[i] = (loop[i + 1] - loop[i]).norm();
    if (spacing[i] <= kDuplicateDistance) {
      throw pointError("duplicate_point", points, lines, i + 1,
                       "repeats the previous point " + std::to_string(i));
    }
  }
  const double gap = (loop.front() - loop.back()).norm();
  spacing[n - 1] = gap;
  const double length = perimeter(loop);
  if (length < kMinLength || length > kMaxLength) {
    throw TrackError("implausible_units", "the closed centre line is " + number(length, "%.4g") +
                                              " m long (plausible: 20 m to 50 km); looks like "
                                              "wrong units, expected metres");
  }
  std::vector<double> sorted(spacing.begin(), spacing.end() - 1);
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2),
                   sorted.end());
  const double median_spacing = sorted[sorted.size() / 2];
  const double max_gap = std::max(3.0 * median_spacing, 5.0);
  if (gap > max_gap) {
    throw pointError(
        "not_closed", points, lines, n - 1,
        "the last point is " + number(gap) + " m from the first point " +
            formatPosition(points[0].x, points[0].y) + " (allowed: " + number(max_gap) +
            " m = max(3 x median spacing, 5 m)); the centre line must be a closed loop");
  }
  if (const auto crossing = findSelfCrossing(loop)) {
    const std::size_t i = crossing->first_segment, j = crossing->second_segment;
    throw TrackError("self_intersecting",
                     "segment " + std::to_string(i) + "-" + std::to_string((i + 1) % n) +
                         " crosses segment " + std::to_string(j) + "-" +
                         std::to_string((j + 1) % n) + " at " +
                         formatPosition(crossing->position.x(), crossing->position.y()) +
                         (lineOf(lines, i) ? " (lines " + std::to_string(*lineOf(lines, i)) +
                                                 " and " + std::to_string(*lineOf(lines, j)) + ")"
                                           : std::string()),
                     lineOf(lines, i), static_cast<int>(i));
  }
}

}  // namespace pitwall
