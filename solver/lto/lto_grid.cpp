#include "solver/lto/lto_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "solver/lto/lto_options.hpp"
#include "solver/track/track.hpp"

namespace pitwall {

int defaultLtoNodes(const Track& track, LtoScheme scheme) {
  return defaultLtoNodes(track.length(), track.maxAbsCurvature(), scheme);
}

int defaultLtoNodes(double track_length_m, double max_abs_curvature_per_m, LtoScheme scheme) {
  if (scheme == LtoScheme::Euler) {
    const int needed = static_cast<int>(std::ceil(track_length_m / kMaxEulerNodeSpacing)) - 1;
    return std::max(1000, needed);
  }
  const double radius = 1.0 / std::max(max_abs_curvature_per_m, 1e-6);
  const double spacing = std::clamp(0.3 * radius, 0.5, 3.0);
  return std::max(50, static_cast<int>(std::ceil(track_length_m / spacing)) - 1);
}

StageData stageDataAt(const Track& track, double s, double inset) {
  return StageData{track.curvature(s), track.widthLeft(s) - inset, track.widthRight(s) - inset};
}

LtoGrid makeLtoGridAt(const Track& track, const std::vector<double>& node_s, LtoScheme scheme,
                      double inset) {
  LtoGrid grid = makeLtoGridAt(node_s, track.length(), scheme,
                               [&track, inset](double s) { return stageDataAt(track, s, inset); });
  grid.inset = inset;
  return grid;
}

LtoGrid makeLtoGridAt(const std::vector<double>& node_s, double length, LtoScheme scheme,
                      const std::function<StageData(double)>& path) {
  const SchemeTable& table = schemeTable(scheme);
  LtoGrid grid;
  grid.scheme = scheme;
  grid.points_per_interval = table.points_per_interval;
  grid.length = length;
  const int intervals = static_cast<int>(node_s.size());
  const int ppi = grid.points_per_interval;
  const int count = intervals * ppi;
  grid.interval_ds.resize(intervals);
  grid.s.resize(count);
  grid.stages.resize(count);
  grid.time_weight.assign(count, 0.0);
  grid.regularization_weight.assign(count, 0.0);
  for (int k = 0; k < intervals; ++k) {
    const double end = k + 1 < intervals ? node_s[k + 1] : grid.length;
    const double ds = end - node_s[k];
    if (!(ds > 0.0)) throw std::invalid_argument("LTO grid nodes must increase in s");
    grid.interval_ds[k] = ds;
    for (int j = 0; j < ppi; ++j) {
      const int p = k * ppi + j;
      const double s = node_s[k] + ds * j / ppi;
      grid.s[p] = s;
      grid.stages[p] = path(s);
    }
    for (int j = 0; j <= ppi; ++j) {
      const int p = (k * ppi + j) % count;
      grid.time_weight[p] += table.quadrature[j] * ds;
      grid.regularization_weight[p] +=
          table.per_node_regularization ? table.quadrature[j] : table.quadrature[j] * ds;
    }
  }
  return grid;
}

LtoGrid makeLtoGrid(const Track& track, int nodes, LtoScheme scheme, double inset) {
  if (nodes < 10) {
    throw std::invalid_argument("nodes must be at least 10, got " + std::to_string(nodes));
  }
  const int intervals = nodes + 1;
  std::vector<double> node_s(intervals);
  const double ds = track.length() / intervals;
  for (int k = 0; k < intervals; ++k) node_s[k] = k * ds;
  return makeLtoGridAt(track, node_s, scheme, inset);
}

LtoGrid refineLtoGrid(const Track& track, const LtoGrid& grid, const std::vector<int>& pieces) {
  std::vector<double> node_s;
  node_s.reserve(grid.interval_ds.size() * 2);
  for (int k = 0; k < grid.intervalCount(); ++k) {
    const double start = grid.s[k * grid.points_per_interval];
    for (int j = 0; j < pieces[k]; ++j)
      node_s.push_back(start + grid.interval_ds[k] * j / pieces[k]);
  }
  return makeLtoGridAt(track, node_s, grid.scheme, grid.inset);
}

}  // namespace pitwall
