#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "solver/track/closed_polyline.hpp"

namespace pitwall {

// The segments of a closed polyline binned into a uniform grid over its bounding box, for
// nearest-point queries and crossing tests in near-linear time.
//
// The cell size is the caller's preferred size, raised so that both the number of cells and
// the number of (segment, cell) entries stay O(n): at least perimeter / n (so long segments
// cover few cells) and at least sqrt(area / 4n) of the bounding box (so a few far-apart
// points cannot ask for 10^13 cells). A segment is entered in every cell it passes through
// (conservatively: the cells of the bounding box of each cell-long piece of it).
class SegmentGrid {
 public:
  explicit SegmentGrid(const Loop& loop, double preferred_cell = 0.0);

  double cellSize() const { return cell_; }
  std::size_t cellCount() const { return offsets_.size() - 1; }
  // Segment indices entered in cell `c` (each at most once), in increasing order.
  const std::uint32_t* cellBegin(std::size_t c) const { return entries_.data() + offsets_[c]; }
  const std::uint32_t* cellEnd(std::size_t c) const { return entries_.data() + offsets_[c + 1]; }

  // Same result as closestPoint(loop, p), ties to the lowest segment, searching outwards
  // ring by ring from p's cell until no farther cell can hold a closer segment.
  PolylinePoint closest(const Eigen::Vector2d& p) const;

 private:
  template <class Visit>
  void forEachCellOf(std::size_t segment, Visit&& visit) const;
  void closestOnSegment(std::size_t i, const Eigen::Vector2d& p, PolylinePoint& best) const;

  const Loop& loop_;
  std::vector<double> arc_;  // arc length at each vertex, summed like closestPoint does
  Eigen::Vector2d origin_;
  double cell_ = 1.0;
  long nx_ = 1;
  long ny_ = 1;
  std::vector<std::size_t>
      offsets_;  // CSR layout: cell c holds entries_[offsets_[c], offsets_[c+1])
  std::vector<std::uint32_t> entries_;
};

}  // namespace pitwall
