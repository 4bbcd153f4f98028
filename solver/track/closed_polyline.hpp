#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

// Geometry on closed polylines (the last vertex connects back to the first).
namespace pitwall {

using Loop = std::vector<Eigen::Vector2d>;

struct PolylinePoint {
  Eigen::Vector2d point;
  double distance;      // from the query point
  std::size_t segment;  // segment from vertex `segment` to vertex `segment + 1` (mod n)
  double arc_length;    // along the loop from vertex 0
};

double perimeter(const Loop& loop);
// Positive when the loop runs counter-clockwise.
double signedArea(const Loop& loop);
bool containsPoint(const Loop& loop, const Eigen::Vector2d& p);
// Brute force over all segments; the loops here have at most a few thousand vertices.
PolylinePoint closestPoint(const Loop& loop, const Eigen::Vector2d& p);
// `count` points at equal arc-length spacing, the first one `start_arc_length` along the loop.
Loop resampleLoop(const Loop& loop, std::size_t count, double start_arc_length = 0.0);
// Same, carrying one value per vertex that is interpolated linearly along with the position.
void resampleLoopWithValues(const Loop& loop, const std::vector<Eigen::Vector2d>& values,
                            std::size_t count, Loop& out_loop,
                            std::vector<Eigen::Vector2d>& out_values);

// Intersection point of segments [a0,a1] and [b0,b1], end points included; false if they do not
// meet or are parallel. Callers skip pairs of neighbouring segments, which share a vertex.
bool segmentsCross(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, const Eigen::Vector2d& b0,
                   const Eigen::Vector2d& b1, Eigen::Vector2d& crossing);

}  // namespace pitwall
