#include "solver/track/cone_loop.hpp"

#include <algorithm>
#include <limits>

namespace pitwall {

std::vector<std::size_t> orderConeLoop(const std::vector<Eigen::Vector2d>& cones) {
  const std::size_t n = cones.size();
  std::vector<std::size_t> tour;
  tour.reserve(n);
  std::vector<bool> visited(n, false);
  std::size_t current = 0;
  for (std::size_t k = 0; k < n; ++k) {
    tour.push_back(current);
    visited[current] = true;
    double best = std::numeric_limits<double>::infinity();
    std::size_t next = current;
    for (std::size_t j = 0; j < n; ++j) {
      const double d = (cones[j] - cones[current]).squaredNorm();
      if (!visited[j] && d < best) {
        best = d;
        next = j;
      }
    }
    current = next;
  }
  const auto dist = [&](std::size_t a, std::size_t b) { return (cones[a] - cones[b]).norm(); };
  bool improved = true;
  // Bounded number of sweeps; each improving move shortens the tour, so this terminates anyway.
  // A sweep costs n^2/2 pair tests: about 4·10^7 in all at most (ordinary maps converge in a
  // handful of sweeps).
  const double pairs = 0.5 * static_cast<double>(n) * static_cast<double>(n);
  const int max_sweeps = static_cast<int>(std::clamp(4e7 / std::max(pairs, 1.0), 20.0, 1000.0));
  for (int sweep = 0; improved && sweep < max_sweeps; ++sweep) {
    improved = false;
    for (std::size_t i = 0; i + 2 < n; ++i) {
      for (std::size_t j = i + 2; j < n; ++j) {
        if (i == 0 && j == n - 1) continue;
        const std::size_t a = tour[i], b = tour[i + 1], c = tour[j], d = tour[(j + 1) % n];
        if (dist(a, c) + dist(b, d) < dist(a, b) + dist(c, d) - 1e-9) {
          std::reverse(tour.begin() + static_cast<long>(i) + 1,
                       tour.begin() + static_cast<long>(j) + 1);
          improved = true;
        }
      }
    }
  }
  return tour;
}

}  // namespace pitwall
