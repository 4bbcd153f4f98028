#pragma once

#include <optional>

#include "solver/track/closed_polyline.hpp"

namespace pitwall {

struct LoopCrossing {
  std::size_t first_segment;  // lower segment index
  std::size_t second_segment;
  Eigen::Vector2d position;
};

// First crossing of two non-adjacent segments of a closed polyline, if any. Segments are binned
// into a uniform grid (SegmentGrid: O(n) cells and entries whatever the spacing) so that only
// nearby pairs are tested: O(n) for ordinary tracks instead of the O(n^2) of all pairs.
std::optional<LoopCrossing> findSelfCrossing(const Loop& loop);

}  // namespace pitwall
