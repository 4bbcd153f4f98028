#include "solver/track/loop_crossing.hpp"

#include <algorithm>
#include <cmath>

#include "solver/track/segment_grid.hpp"

namespace pitwall {

std::optional<LoopCrossing> findSelfCrossing(const Loop& loop) {
  const std::size_t n = loop.size();
  if (n < 4) return std::nullopt;
  std::vector<double> lengths(n);
  for (std::size_t i = 0; i < n; ++i) lengths[i] = (loop[(i + 1) % n] - loop[i]).norm();
  std::vector<double> sorted = lengths;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(n / 2), sorted.end());
  // Twice the median spacing suits an ordinary track; the grid raises it where the points are
  // few and far apart (issue 14 #2: 10^13 cells for points 3 µm apart plus one 70 m away).
  const SegmentGrid grid(loop, 2.0 * sorted[n / 2]);
  std::optional<LoopCrossing> first;
  for (std::size_t c = 0; c < grid.cellCount(); ++c) {
    const std::uint32_t* begin = grid.cellBegin(c);
    const std::uint32_t* end = grid.cellEnd(c);
    for (const std::uint32_t* a = begin; a != end; ++a) {
      for (const std::uint32_t* b = a + 1; b != end; ++b) {
        const std::size_t i = *a;  // cells list their segments in increasing order
        const std::size_t j = *b;
        if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
        Eigen::Vector2d crossing;
        if (segmentsCross(loop[i], loop[(i + 1) % n], loop[j], loop[(j + 1) % n], crossing)) {
          // Report the same crossing whatever the cell order: the lowest segment pair.
          if (!first || i < first->first_segment ||
              (i == first->first_segment && j < first->second_segment)) {
            first = LoopCrossing{i, j, crossing};
          }
        }
      }
    }
  }
  return first;
}

}  // namespace pitwall
