#include "solver/sim/solve_time_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace pitwall {

SolveTimeStats summarizeSolveTimes(std::vector<double> ms) {
  SolveTimeStats stats;
  if (ms.empty()) return stats;
  std::sort(ms.begin(), ms.end());
  const std::size_t n = ms.size();
  stats.median_ms = n % 2 == 1 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
  const auto rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n)));
  stats.p99_ms = ms[std::clamp<std::size_t>(rank, 1, n) - 1];
  stats.max_ms = ms.back();
  return stats;
}

}  // namespace pitwall
