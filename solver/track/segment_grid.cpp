#include "solver/track/segment_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pitwall {

SegmentGrid::SegmentGrid(const Loop& loop, double preferred_cell) : loop_(loop) {
  const std::size_t n = loop.size();
  arc_.assign(n + 1, 0.0);
  Eigen::Vector2d lo = n ? loop.front() : Eigen::Vector2d::Zero();
  Eigen::Vector2d hi = lo;
  for (std::size_t i = 0; i < n; ++i) {
    arc_[i + 1] = arc_[i] + (loop[(i + 1) % n] - loop[i]).norm();
    lo = lo.cwiseMin(loop[i]);
    hi = hi.cwiseMax(loop[i]);
  }
  origin_ = lo;
  const Eigen::Vector2d size = hi - lo;
  const double count = static_cast<double>(std::max<std::size_t>(n, 1));
  const double scale =
      std::max({1.0, std::abs(lo.x()), std::abs(lo.y()), std::abs(hi.x()), std::abs(hi.y())});
  cell_ = std::max({preferred_cell, arc_[n] / count, std::sqrt(size.x() * size.y() / (4.0 * count)),
                    1e-9 * scale});
  nx_ = static_cast<long>(std::floor(size.x() / cell_)) + 1;
  ny_ = static_cast<long>(std::floor(size.y() / cell_)) + 1;

  std::vector<std::size_t> counts(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) forEachCellOf(i, [&](std::size_t c) { ++counts[c + 1]; });
  for (std::size_t c = 1; c < counts.size(); ++c) counts[c] += counts[c - 1];
  offsets_ = counts;
  entries_.resize(offsets_.back());
  std::vector<std::size_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    forEachCellOf(i, [&](std::size_t c) { entries_[fill[c]++] = static_cast<std::uint32_t>(i); });
  }
}

// Calls visit(cell) once for every cell segment i passes through.
template <class Visit>
void SegmentGrid::forEachCellOf(std::size_t i, Visit&& visit) const {
  const Eigen::Vector2d& a = loop_[i];
  const Eigen::Vector2d& b = loop_[(i + 1) % loop_.size()];
  const auto cellX = [&](double x) {
    return std::clamp(static_cast<long>(std::floor((x - origin_.x()) / cell_)), 0L, nx_ - 1);
  };
  const auto cellY = [&](double y) {
    return std::clamp(static_cast<long>(std::floor((y - origin_.y()) / cell_)), 0L, ny_ - 1);
  };
  const long pieces = std::max(1L, static_cast<long>(std::ceil((b - a).norm() / cell_)));
  // Consecutive pieces share cells; a cell is reported once per segment (kept in `seen`).
  long seen[8];
  int seen_count = 0;
  for (long k = 0; k < pieces; ++k) {
    const Eigen::Vector2d p0 = a + (b - a) * (static_cast<double>(k) / static_cast<double>(pieces));
    const Eigen::Vector2d p1 =
        a + (b - a) * (static_cast<double>(k + 1) / static_cast<double>(pieces));
    const long x0 = cellX(std::min(p0.x(), p1.x())), x1 = cellX(std::max(p0.x(), p1.x()));
    const long y0 = cellY(std::min(p0.y(), p1.y())), y1 = cellY(std::max(p0.y(), p1.y()));
    long current[8];
    int current_count = 0;
    for (long cx = x0; cx <= x1; ++cx) {
      for (long cy = y0; cy <= y1; ++cy) {
        const long c = cx * ny_ + cy;
        current[current_count++] = c;
        if (std::find(seen, seen + seen_count, c) == seen + seen_count) {
          visit(static_cast<std::size_t>(c));
        }
      }
    }
    std::copy(current, current + current_count, seen);
    seen_count = current_count;
  }
}

void SegmentGrid::closestOnSegment(std::size_t i, const Eigen::Vector2d& p,
                                   PolylinePoint& best) const {
  const Eigen::Vector2d& a = loop_[i];
  const Eigen::Vector2d d = loop_[(i + 1) % loop_.size()] - a;
  const double length_sq = d.squaredNorm();
  const double t = length_sq > 0.0 ? std::clamp((p - a).dot(d) / length_sq, 0.0, 1.0) : 0.0;
  const Eigen::Vector2d q = a + t * d;
  const double distance = (p - q).norm();
  if (distance < best.distance || (distance == best.distance && i < best.segment)) {
    best = {q, distance, i, arc_[i] + t * std::sqrt(length_sq)};
  }
}

PolylinePoint SegmentGrid::closest(const Eigen::Vector2d& p) const {
  PolylinePoint best{loop_.front(), std::numeric_limits<double>::infinity(),
                     std::numeric_limits<std::size_t>::max(), 0.0};
  const long qx = static_cast<long>(std::floor((p.x() - origin_.x()) / cell_));
  const long qy = static_cast<long>(std::floor((p.y() - origin_.y()) / cell_));
  // Rings nearer than the grid are empty; rings beyond it hold nothing new.
  const long first = std::max({0L, -qx, qx - (nx_ - 1), -qy, qy - (ny_ - 1)});
  const long last = std::max({qx, nx_ - 1 - qx, qy, ny_ - 1 - qy, first});
  const auto visitCell = [&](long cx, long cy) {
    const std::size_t c = static_cast<std::size_t>(cx * ny_ + cy);
    for (const std::uint32_t* it = cellBegin(c); it != cellEnd(c); ++it)
      closestOnSegment(*it, p, best);
  };
  for (long r = first; r <= last; ++r) {
    const long x0 = std::max(0L, qx - r), x1 = std::min(nx_ - 1, qx + r);
    const long y0 = std::max(0L, qy - r + 1), y1 = std::min(ny_ - 1, qy + r - 1);
    for (const long cy : {qy - r, qy + r}) {
      if (cy < 0 || cy >= ny_ || (r == 0 && cy != qy)) continue;
      for (long cx = x0; cx <= x1; ++cx) visitCell(cx, cy);
      if (r == 0) break;
    }
    for (const long cx : {qx - r, qx + r}) {
      if (r == 0 || cx < 0 || cx >= nx_) continue;
      for (long cy = y0; cy <= y1; ++cy) visitCell(cx, cy);
    }
    // Every cell of ring r + 1 and beyond is at least r cells away from p.
    if (best.distance < static_cast<double>(r) * cell_) break;
  }
  if (best.segment == std::numeric_limits<std::size_t>::max()) best.segment = 0;
  return best;
}

}  // namespace pitwall
