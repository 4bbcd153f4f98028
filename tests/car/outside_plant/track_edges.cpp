#include "tests/car/outside_plant/track_edges.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace outside {
namespace {

constexpr double kSampleSpacingM = 0.25;
// Segments searched either side of the previous closest one: 0.25 m samples give +-20 m, far
// more than a car moves in a millisecond, and a cone edge (3-5 m between cones) the whole lap.
constexpr int kWindow = 80;

struct CentrePoint {
  Point p;
  double w_right = 0.0;
  double w_left = 0.0;
};

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::vector<Point> conesOf(const YAML::Node& root, const char* key, const std::string& path) {
  const YAML::Node list = root[key];
  if (!list || !list.IsSequence() || list.size() < 3) {
    throw std::runtime_error(path + ": '" + key + "' needs at least 3 cones");
  }
  std::vector<Point> cones;
  for (const auto& cone : list) {
    if (!cone.IsSequence() || cone.size() < 2) {
      throw std::runtime_error(path + ": a cone of '" + key + "' is not [x, y]");
    }
    cones.push_back({cone[0].as<double>(), cone[1].as<double>()});
  }
  return cones;
}

std::vector<CentrePoint> readCentreLine(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open track file " + path);
  std::vector<CentrePoint> points;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ';', ',');
    std::stringstream fields(line);
    std::string field;
    std::vector<double> values;
    bool numeric = true;
    while (std::getline(fields, field, ',')) {
      try {
        std::size_t used = 0;
        values.push_back(std::stod(field, &used));
        if (field.find_first_not_of(" \t", used) != std::string::npos) numeric = false;
      } catch (const std::exception&) {
        numeric = false;
      }
    }
    if (!numeric) {
      if (points.empty()) continue;  // a header line
      throw std::runtime_error(path + ":" + std::to_string(number) + ": not a number");
    }
    if (values.size() < 4) {
      throw std::runtime_error(path + ":" + std::to_string(number) +
                               ": expected x, y, w_right, w_left");
    }
    points.push_back({{values[0], values[1]}, values[2], values[3]});
  }
  if (points.size() < 4) throw std::runtime_error(path + ": fewer than 4 centre-line points");
  const Point& a = points.front().p;
  const Point& b = points.back().p;
  if (std::hypot(a.x - b.x, a.y - b.y) < 1e-6) points.pop_back();
  return points;
}

// Uniform Catmull-Rom between p1 and p2 at u in [0, 1], and its derivative.
Point catmullRom(const Point& p0, const Point& p1, const Point& p2, const Point& p3, double u,
                 Point& tangent) {
  const auto blend = [u](double a, double b, double c, double d) {
    return 0.5 * (2.0 * b + (-a + c) * u + (2.0 * a - 5.0 * b + 4.0 * c - d) * u * u +
                  (-a + 3.0 * b - 3.0 * c + d) * u * u * u);
  };
  const auto slope = [u](double a, double b, double c, double d) {
    return 0.5 * ((-a + c) + 2.0 * (2.0 * a - 5.0 * b + 4.0 * c - d) * u +
                  3.0 * (-a + 3.0 * b - 3.0 * c + d) * u * u);
  };
  tangent = {slope(p0.x, p1.x, p2.x, p3.x), slope(p0.y, p1.y, p2.y, p3.y)};
  return {blend(p0.x, p1.x, p2.x, p3.x), blend(p0.y, p1.y, p2.y, p3.y)};
}

TrackEdges edgesOfCentreLine(const std::vector<CentrePoint>& c) {
  const int n = static_cast<int>(c.size());
  std::vector<Point> left;
  std::vector<Point> right;
  for (int i = 0; i < n; ++i) {
    const CentrePoint& a = c[(i + n - 1) % n];
    const CentrePoint& b = c[i];
    const CentrePoint& d = c[(i + 1) % n];
    const CentrePoint& e = c[(i + 2) % n];
    const double chord = std::hypot(d.p.x - b.p.x, d.p.y - b.p.y);
    const int pieces = std::max(1, static_cast<int>(std::ceil(chord / kSampleSpacingM)));
    for (int k = 0; k < pieces; ++k) {
      const double u = static_cast<double>(k) / pieces;
      Point t;
      const Point p = catmullRom(a.p, b.p, d.p, e.p, u, t);
      const double norm = std::hypot(t.x, t.y);
      const Point normal_left{-t.y / norm, t.x / norm};
      const double wl = b.w_left + u * (d.w_left - b.w_left);
      const double wr = b.w_right + u * (d.w_right - b.w_right);
      left.push_back({p.x + wl * normal_left.x, p.y + wl * normal_left.y});
      right.push_back({p.x - wr * normal_left.x, p.y - wr * normal_left.y});
    }
  }
  return TrackEdges(std::move(left), std::move(right));
}

}  // namespace

Edge::Edge(std::vector<Point> points) : points_(std::move(points)) {
  if (points_.size() < 3) throw std::runtime_error("an edge needs at least 3 points");
}

Edge::Nearest Edge::onSegment(const Point& p, int i) const {
  const int n = size();
  const Point& a = points_[i];
  const Point& b = points_[(i + 1) % n];
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double u = len2 > 0.0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  const double qx = a.x + u * dx;
  const double qy = a.y + u * dy;
  Nearest out;
  out.distance = std::hypot(p.x - qx, p.y - qy);
  out.segment = i;
  // The side: of this segment where the closest point lies inside it; at a vertex, of the mean
  // direction of the two segments that meet there (the pseudo-normal), which is right on both
  // sides of a convex and of a concave corner.
  double tx = dx;
  double ty = dy;
  if (u <= 0.0 || u >= 1.0) {
    const int j = u <= 0.0 ? (i + n - 1) % n : (i + 1) % n;
    const Point& c = points_[j];
    const Point& d = points_[(j + 1) % n];
    const double l1 = std::sqrt(len2);
    const double l2 = std::hypot(d.x - c.x, d.y - c.y);
    if (l1 > 0.0 && l2 > 0.0) {
      tx = dx / l1 + (d.x - c.x) / l2;
      ty = dy / l1 + (d.y - c.y) / l2;
    }
  }
  const double cross = tx * (p.y - qy) - ty * (p.x - qx);
  out.side = cross >= 0.0 ? 1 : -1;
  return out;
}

Edge::Nearest Edge::nearest(const Point& p) const {
  Nearest best;
  best.distance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < size(); ++i) {
    const Nearest c = onSegment(p, i);
    if (c.distance < best.distance) best = c;
  }
  return best;
}

Edge::Nearest Edge::nearest(const Point& p, int hint, int window) const {
  const int n = size();
  if (2 * window + 1 >= n) return nearest(p);
  Nearest best;
  best.distance = std::numeric_limits<double>::infinity();
  for (int k = -window; k <= window; ++k) {
    const Nearest c = onSegment(p, ((hint + k) % n + n) % n);
    if (c.distance < best.distance) best = c;
  }
  return best;
}

TrackEdges::TrackEdges(std::vector<Point> left, std::vector<Point> right)
    : left_(std::move(left)), right_(std::move(right)) {}

TrackEdges TrackEdges::fromFile(const std::string& path) {
  if (endsWith(path, ".yaml") || endsWith(path, ".yml")) {
    YAML::Node root;
    try {
      root = YAML::LoadFile(path);
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(path + ": " + e.what());
    }
    return TrackEdges(conesOf(root, "cones_left", path), conesOf(root, "cones_right", path));
  }
  return edgesOfCentreLine(readCentreLine(path));
}

EdgeTracker::EdgeTracker(const TrackEdges& edges) : edges_(edges) {}

double EdgeTracker::excess(const Point& reference, const Point* corners, int count) {
  const Edge& left = edges_.left();
  const Edge& right = edges_.right();
  hint_left_ = hint_left_ < 0 ? left.nearest(reference).segment
                              : left.nearest(reference, hint_left_, kWindow).segment;
  hint_right_ = hint_right_ < 0 ? right.nearest(reference).segment
                                : right.nearest(reference, hint_right_, kWindow).segment;
  double worst = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < count; ++i) {
    const Edge::Nearest l = left.nearest(corners[i], hint_left_, kWindow);
    const Edge::Nearest r = right.nearest(corners[i], hint_right_, kWindow);
    // Outside means left of the left edge or right of the right edge.
    const double past_left = l.side > 0 ? l.distance : -l.distance;
    const double past_right = r.side < 0 ? r.distance : -r.distance;
    worst = std::max(worst, std::max(past_left, past_right));
  }
  return worst;
}

}  // namespace outside
