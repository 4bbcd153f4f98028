#pragma once

// The outside plant's own track geometry: the two edges as closed polylines, straight from the
// track file (no smoothing, no solver/ code). A cone map's edges are the straight lines from cone
// to cone (the FS rules' boundary); a centre line with widths is interpolated with a periodic
// Catmull-Rom spline every 0.25 m and offset along its own normals by the widths.

#include <string>
#include <vector>

namespace outside {

struct Point {
  double x = 0.0;
  double y = 0.0;
};

// One closed edge, in driving order.
class Edge {
 public:
  explicit Edge(std::vector<Point> points);

  struct Nearest {
    double distance = 0.0;
    int side = 0;     // +1: p is to the left of the edge's direction, -1: to the right
    int segment = 0;  // index of the segment of the closest point
  };
  // Closest point over all segments.
  Nearest nearest(const Point& p) const;
  // Closest point among the segments within `window` of `hint` (indices wrap).
  Nearest nearest(const Point& p, int hint, int window) const;
  int size() const { return static_cast<int>(points_.size()); }
  const std::vector<Point>& points() const { return points_; }

 private:
  Nearest onSegment(const Point& p, int i) const;
  std::vector<Point> points_;
};

class TrackEdges {
 public:
  // fssim YAML cone maps (cones_left / cones_right in driving order) and CSV centre lines
  // `x, y, w_right, w_left` (TUM racetrack-database, EPFL track_database); throws naming the file
  // and line for anything else.
  static TrackEdges fromFile(const std::string& path);

  TrackEdges(std::vector<Point> left, std::vector<Point> right);

  const Edge& left() const { return left_; }
  const Edge& right() const { return right_; }

 private:
  Edge left_;
  Edge right_;
};

// Follows one car along the edges: how far its outline is past an edge (> 0: that far outside,
// <= 0: inside with that clearance), searched near the car's previous place for speed.
class EdgeTracker {
 public:
  explicit EdgeTracker(const TrackEdges& edges);
  // The largest excess of the given points (the car's corners) near the reference point (CoG).
  double excess(const Point& reference, const Point* corners, int count);

 private:
  const TrackEdges& edges_;
  int hint_left_ = -1;
  int hint_right_ = -1;
};

}  // namespace outside
