#include "solver/track/closed_polyline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pitwall {

double perimeter(const Loop& loop) {
  double total = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i)
    total += (loop[(i + 1) % loop.size()] - loop[i]).norm();
  return total;
}

double signedArea(const Loop& loop) {
  double twice = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Eigen::Vector2d& a = loop[i];
    const Eigen::Vector2d& b = loop[(i + 1) % loop.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice;
}

bool containsPoint(const Loop& loop, const Eigen::Vector2d& p) {
  bool inside = false;
  for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
    const Eigen::Vector2d& a = loop[i];
    const Eigen::Vector2d& b = loop[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

PolylinePoint closestPoint(const Loop& loop, const Eigen::Vector2d& p) {
  PolylinePoint best{loop.front(), std::numeric_limits<double>::infinity(), 0, 0.0};
  double arc = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Eigen::Vector2d& a = loop[i];
    const Eigen::Vector2d d = loop[(i + 1) % loop.size()] - a;
    const double length_sq = d.squaredNorm();
    const double t = length_sq > 0.0 ? std::clamp((p - a).dot(d) / length_sq, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d q = a + t * d;
    const double distance = (p - q).norm();
    const double length = std::sqrt(length_sq);
    if (distance < best.distance) best = {q, distance, i, arc + t * length};
    arc += length;
  }
  return best;
}

void resampleLoopWithValues(const Loop& loop, const std::vector<Eigen::Vector2d>& values,
                            std::size_t count, Loop& out_loop,
                            std::vector<Eigen::Vector2d>& out_values) {
  const std::size_t n = loop.size();
  std::vector<double> cumulative(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    cumulative[i + 1] = cumulative[i] + (loop[(i + 1) % n] - loop[i]).norm();
  const double total = cumulative[n];
  out_loop.assign(count, Eigen::Vector2d::Zero());
  out_values.assign(values.empty() ? 0 : count, Eigen::Vector2d::Zero());
  std::size_t segment = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double s = total * static_cast<double>(k) / static_cast<double>(count);
    while (segment + 1 < n && cumulative[segment + 1] <= s) ++segment;
    const double length = cumulative[segment + 1] - cumulative[segment];
    const double t = length > 0.0 ? (s - cumulative[segment]) / length : 0.0;
    const std::size_t next = (segment + 1) % n;
    out_loop[k] = (1.0 - t) * loop[segment] + t * loop[next];
    if (!values.empty()) out_values[k] = (1.0 - t) * values[segment] + t * values[next];
  }
}

Loop resampleLoop(const Loop& loop, std::size_t count, double start_arc_length) {
  Loop shifted = loop;
  if (start_arc_length != 0.0) {
    // Insert the start point as a vertex and rotate the loop so that it comes first.
    const PolylinePoint start = [&] {
      const double total = perimeter(loop);
      double s = std::fmod(start_arc_length, total);
      if (s < 0.0) s += total;
      double arc = 0.0;
      for (std::size_t i = 0; i < loop.size(); ++i) {
        const Eigen::Vector2d d = loop[(i + 1) % loop.size()] - loop[i];
        const double length = d.norm();
        if (arc + length >= s || i + 1 == loop.size()) {
          const double t = length > 0.0 ? std::clamp((s - arc) / length, 0.0, 1.0) : 0.0;
          return PolylinePoint{loop[i] + t * d, 0.0, i, s};
        }
        arc += length;
      }
      return PolylinePoint{loop.front(), 0.0, 0, 0.0};
    }();
    shifted.clear();
    shifted.push_back(start.point);
    for (std::size_t k = 1; k <= loop.size(); ++k) {
      shifted.push_back(loop[(start.segment + k) % loop.size()]);
    }
    if ((shifted.back() - shifted.front()).norm() < 1e-12) shifted.pop_back();
  }
  Loop out;
  std::vector<Eigen::Vector2d> unused;
  resampleLoopWithValues(shifted, {}, count, out, unused);
  return out;
}

bool segmentsCross(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, const Eigen::Vector2d& b0,
                   const Eigen::Vector2d& b1, Eigen::Vector2d& crossing) {
  const Eigen::Vector2d r = a1 - a0;
  const Eigen::Vector2d q = b1 - b0;
  const double denominator = r.x() * q.y() - r.y() * q.x();
  if (std::abs(denominator) < 1e-15) return false;  // parallel: treated as not crossing
  const Eigen::Vector2d w = b0 - a0;
  const double t = (w.x() * q.y() - w.y() * q.x()) / denominator;
  const double u = (w.x() * r.y() - w.y() * r.x()) / denominator;
  // End points count: a loop passing exactly through one of its own vertices also crosses.
  constexpr double kEps = 1e-12;
  if (t < -kEps || t > 1.0 + kEps || u < -kEps || u > 1.0 + kEps) return false;
  crossing = a0 + t * r;
  return true;
}

}  // namespace pitwall
