#include "solver/lto/lto_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "solver/lto/lto_options.hpp"
#include "solver/track/track.hpp"

namespace pitwall {

int defaultLtoNodes(double track_length_m) {
  const int needed = static_cast<int>(std::ceil(track_length_m / kMaxDefaultNodeSpacing)) - 1;
  return std::max(1000, needed);
}

LtoGrid makeLtoGrid(const Track& track, int nodes) {
  if (nodes < 10) {
    throw std::invalid_argument("nodes must be at least 10, got " + std::to_string(nodes));
  }
  LtoGrid grid;
  const int count = nodes + 1;
  grid.length = track.length();
  grid.ds = grid.length / count;
  grid.s.resize(count);
  grid.stages.resize(count);
  for (int k = 0; k < count; ++k) {
    const double s = k * grid.ds;
    grid.s[k] = s;
    grid.stages[k] = {track.curvature(s), track.widthLeft(s), track.widthRight(s)};
  }
  return grid;
}

}  // namespace pitwall
