#include "solver/track/loop_crossing.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace pitwall {

std::optional<LoopCrossing> findSelfCrossing(const Loop& loop) {
  const std::size_t n = loop.size();
  if (n < 4) return std::nullopt;
  std::vector<double> lengths(n);
  for (std::size_t i = 0; i < n; ++i) lengths[i] = (loop[(i + 1) % n] - loop[i]).norm();
  std::vector<double> sorted = lengths;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(n / 2), sorted.end());
  const double cell = std::max(2.0 * sorted[n / 2], 1e-6);

  // Cell key packs two 32-bit cell coordinates; tracks are far smaller than 2^31 cells.
  const auto key = [](long cx, long cy) {
    return (static_cast<unsigned long long>(static_cast<unsigned int>(cx)) << 32) |
           static_cast<unsigned int>(cy);
  };
  std::unordered_map<unsigned long long, std::vector<std::size_t>> grid;
  grid.reserve(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = loop[i];
    const Eigen::Vector2d& b = loop[(i + 1) % n];
    const long x0 = static_cast<long>(std::floor(std::min(a.x(), b.x()) / cell));
    const long x1 = static_cast<long>(std::floor(std::max(a.x(), b.x()) / cell));
    const long y0 = static_cast<long>(std::floor(std::min(a.y(), b.y()) / cell));
    const long y1 = static_cast<long>(std::floor(std::max(a.y(), b.y()) / cell));
    for (long cx = x0; cx <= x1; ++cx)
      for (long cy = y0; cy <= y1; ++cy) grid[key(cx, cy)].push_back(i);
  }
  std::optional<LoopCrossing> first;
  for (const auto& entry : grid) {
    const std::vector<std::size_t>& segments = entry.second;
    for (std::size_t a = 0; a < segments.size(); ++a) {
      for (std::size_t b = a + 1; b < segments.size(); ++b) {
        const std::size_t i = std::min(segments[a], segments[b]);
        const std::size_t j = std::max(segments[a], segments[b]);
        if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a vertex
        Eigen::Vector2d crossing;
        if (segmentsCross(loop[i], loop[(i + 1) % n], loop[j], loop[(j + 1) % n], crossing)) {
          // Report the same crossing whatever the hash order: the lowest segment pair.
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
