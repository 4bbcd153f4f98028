#include "solver/track/cone_centerline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/track/closed_polyline.hpp"
#include "solver/track/cone_loop.hpp"
#include "solver/track/segment_grid.hpp"
#include "solver/track/track_error.hpp"
#include "solver/track/track_limits.hpp"

namespace pitwall {
namespace {

// Boundary loops are resampled this densely so that closest-point widths do not depend on
// where the cones happen to stand.
constexpr double kDenseSpacing = 0.25;
// Spacing of the reconstructed centre line: fine against FS corner radii (>= 4 m).
constexpr double kCenterSpacing = 1.0;
// A gap in a boundary loop longer than this many median cone spacings (and kMinGap) means
// the cones do not enclose a circuit (acceleration strip, open layouts).
constexpr double kGapFactor = 4.0;
constexpr double kMinGap = 15.0;
// A cone whose distance to the opposite boundary exceeds this many median widths has no partner.
constexpr double kUnpairedFactor = 3.0;

struct Boundary {
  const std::vector<Cone>* cones;
  std::string name;
  Loop loop;                       // cone positions in loop order
  std::vector<std::size_t> order;  // loop position -> index in *cones
  Loop dense;
};

double median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2),
                   values.end());
  return values[values.size() / 2];
}

std::string formatXY(const Eigen::Vector2d& p) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.2f, %.2f)", p.x(), p.y());
  return text;
}

std::string describe(const Boundary& boundary, std::size_t index) {
  const Cone& cone = (*boundary.cones)[index];
  std::string text = boundary.name + " cone #" + std::to_string(cone.index);
  if (cone.line > 0) text += " (line " + std::to_string(cone.line) + ")";
  return text + " at " + formatXY(cone.position);
}

TrackError coneError(const std::string& code, const Boundary& boundary, std::size_t index,
                     const std::string& message) {
  const Cone& cone = (*boundary.cones)[index];
  return TrackError(code, describe(boundary, index) + ": " + message,
                    cone.line > 0 ? std::optional<int>(cone.line) : std::nullopt, cone.index);
}

Boundary makeBoundary(const std::vector<Cone>& cones, const std::string& name) {
  Boundary boundary{&cones, name, {}, {}, {}};
  if (cones.size() < 3) {
    throw TrackError("cones_unpaired", "only " + std::to_string(cones.size()) + " " + name +
                                           " cones; a closed course needs at least 3 on each side");
  }
  // Before the O(n^2) ordering and the dense resampling: bounded count, plausible coordinates.
  checkConeCount(name, cones.size());
  std::vector<Eigen::Vector2d> positions;
  for (std::size_t k = 0; k < cones.size(); ++k) {
    checkCoordinate(describe(boundary, k), cones[k].position,
                    cones[k].line > 0 ? std::optional<int>(cones[k].line) : std::nullopt,
                    cones[k].index);
    positions.push_back(cones[k].position);
  }
  boundary.order = orderConeLoop(positions);
  for (std::size_t k : boundary.order) boundary.loop.push_back(positions[k]);

  const std::size_t n = boundary.loop.size();
  std::vector<double> edges(n);
  for (std::size_t k = 0; k < n; ++k)
    edges[k] = (boundary.loop[(k + 1) % n] - boundary.loop[k]).norm();
  const double limit = std::max(kGapFactor * median(edges), kMinGap);
  const auto widest = std::max_element(edges.begin(), edges.end());
  if (*widest > limit) {
    const std::size_t k = static_cast<std::size_t>(widest - edges.begin());
    char gap[32];
    std::snprintf(gap, sizeof gap, "%.1f", *widest);
    throw TrackError("not_closed",
                     "the " + name + " cones do not enclose a closed course: gap of " + gap +
                         " m between " + describe(boundary, boundary.order[k]) + " and " +
                         describe(boundary, boundary.order[(k + 1) % n]) +
                         " (open layouts such as acceleration or skidpad are not "
                         "circuits)",
                     std::nullopt, (*boundary.cones)[boundary.order[k]].index);
  }
  const double length = perimeter(boundary.loop);
  checkConeCourseLength(name, length);  // the dense loop has length / 0.25 m points
  boundary.dense =
      resampleLoop(boundary.loop, static_cast<std::size_t>(std::ceil(length / kDenseSpacing)));
  return boundary;
}

void checkBoundariesPair(const Boundary& left, const Boundary& right) {
  for (std::size_t i = 0; i < left.loop.size(); ++i) {
    for (std::size_t j = 0; j < right.loop.size(); ++j) {
      Eigen::Vector2d crossing;
      if (segmentsCross(left.loop[i], left.loop[(i + 1) % left.loop.size()], right.loop[j],
                        right.loop[(j + 1) % right.loop.size()], crossing)) {
        throw coneError("cones_unpaired", left, left.order[i],
                        "the " + left.name + " boundary crosses the " + right.name +
                            " boundary at " + formatXY(crossing) + " (next to " +
                            describe(right, right.order[j]) + ")");
      }
    }
  }
  const bool left_inside = std::abs(signedArea(left.loop)) < std::abs(signedArea(right.loop));
  const Boundary& inner = left_inside ? left : right;
  const Boundary& outer = left_inside ? right : left;
  for (std::size_t i = 0; i < inner.loop.size(); ++i) {
    if (!containsPoint(outer.loop, inner.loop[i])) {
      throw coneError("cones_unpaired", inner, inner.order[i],
                      "lies outside the loop of the " + outer.name +
                          " cones; the two boundaries do not enclose one track");
    }
  }
  std::vector<double> distances;
  for (const Boundary* side : {&left, &right}) {
    const Boundary& other = side == &left ? right : left;
    for (const Eigen::Vector2d& p : side->loop)
      distances.push_back(closestPoint(other.loop, p).distance);
  }
  const double limit = kUnpairedFactor * median(distances);
  std::size_t k = 0;
  for (const Boundary* side : {&left, &right}) {
    for (std::size_t i = 0; i < side->loop.size(); ++i, ++k) {
      if (distances[k] > limit) {
        char text[96];
        std::snprintf(
            text, sizeof text,
            "%.1f m from the nearest opposite cone line (more than %.0fx the median width %.2f m)",
            distances[k], kUnpairedFactor, limit / kUnpairedFactor);
        throw coneError("cones_unpaired", *side, side->order[i], text);
      }
    }
  }
}

Loop leftNormals(const Loop& loop) {
  const std::size_t n = loop.size();
  Loop normals(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d t = (loop[(i + 1) % n] - loop[(i + n - 1) % n]).normalized();
    normals[i] = Eigen::Vector2d(-t.y(), t.x());
  }
  return normals;
}

}  // namespace

TrackSource centerlineFromCones(const ConeMap& cones, TrackFormat format) {
  const Boundary left = makeBoundary(cones.left, cones.left_name);
  const Boundary right = makeBoundary(cones.right, cones.right_name);
  checkBoundariesPair(left, right);

  // Midpoints between each point of the outer boundary and its closest point on the inner one.
  // Driving from the outer side keeps the midpoints in order through hairpins, where the inner
  // boundary's closest points would jump across the apex.
  const bool left_inside = std::abs(signedArea(left.loop)) < std::abs(signedArea(right.loop));
  const Boundary& outer = left_inside ? right : left;
  // Near-linear closest points on the dense boundaries (brute force was O(n·m) per pass).
  const SegmentGrid left_grid(left.dense);
  const SegmentGrid right_grid(right.dense);
  const SegmentGrid& inner_grid = left_inside ? left_grid : right_grid;
  Loop midpoints;
  for (const Eigen::Vector2d& p : outer.dense) {
    const Eigen::Vector2d m = 0.5 * (p + inner_grid.closest(p).point);
    if (midpoints.empty() || (m - midpoints.back()).norm() > 1e-3) midpoints.push_back(m);
  }
  // Blue (left) on the inner side means the course runs counter-clockwise.
  if ((signedArea(midpoints) > 0.0) != left_inside)
    std::reverse(midpoints.begin(), midpoints.end());

  auto count = [](const Loop& loop) {
    return std::max<std::size_t>(
        10, static_cast<std::size_t>(std::lround(perimeter(loop) / kCenterSpacing)));
  };
  Loop center = resampleLoop(midpoints, count(midpoints));
  // Re-centre between the two cone lines: closest-point midpoints sit off-centre where the
  // boundaries are not parallel (corner entries, width changes).
  for (int iteration = 0; iteration < 3; ++iteration) {
    const Loop normals = leftNormals(center);
    for (std::size_t i = 0; i < center.size(); ++i) {
      const double to_left = left_grid.closest(center[i]).distance;
      const double to_right = right_grid.closest(center[i]).distance;
      center[i] += 0.5 * (to_left - to_right) * normals[i];
    }
    center = resampleLoop(center, count(center));
  }

  // The lap starts at the start line (big orange cones), else at the start pose, else origin.
  Eigen::Vector2d start = cones.start_position.value_or(Eigen::Vector2d::Zero());
  if (!cones.big_orange.empty()) {
    start.setZero();
    for (const Cone& cone : cones.big_orange) start += cone.position;
    start /= static_cast<double>(cones.big_orange.size());
  }
  center = resampleLoop(center, count(center), closestPoint(center, start).arc_length);

  TrackSource source{format, {}, {}, true, 0.0};
  for (const Eigen::Vector2d& p : center) {
    source.points.push_back(
        {p.x(), p.y(), right_grid.closest(p).distance, left_grid.closest(p).distance});
  }
  std::vector<double> edges;
  for (const Boundary* side : {&left, &right}) {
    for (std::size_t k = 0; k < side->loop.size(); ++k) {
      edges.push_back((side->loop[(k + 1) % side->loop.size()] - side->loop[k]).norm());
    }
  }
  // The midpoint line carries kinks at the cone spacing; cut off well above it.
  source.smoothing_wavelength_hint_m = std::max(2.5 * median(edges), 8.0);
  return source;
}

}  // namespace pitwall
