#pragma once

#include <functional>
#include <vector>

#include "solver/lto/lto_scheme.hpp"
#include "solver/lto/lto_stage.hpp"

namespace pitwall {

class Track;

// The reference path sampled at the LTO's collocation points. The loop is cut into intervals
// k = 0..K-1 between nodes s_k (node K is node 0 again: periodicity), uniform unless refined;
// schemes with a midpoint add one at the middle of each interval. Points are stored in s order:
// node 0, [mid 0], node 1, ...
struct LtoGrid {
  LtoScheme scheme = LtoScheme::HermiteSimpson;
  int points_per_interval = 1;
  double length = 0.0;
  // How far inside the track edges the constraints keep the car's outline [m]: the widths of
  // every stage are the track's less this (lto_corridor.hpp).
  double inset = 0.0;
  std::vector<double> interval_ds;  // per interval [m]
  std::vector<double> s;            // per point [m]
  std::vector<StageData> stages;    // per point
  // Objective weights per point: w_p on 1/s-dot [m] (the scheme's quadrature) and on the
  // regulariser (the same, or 1 per node for the paper's Euler).
  std::vector<double> time_weight;
  std::vector<double> regularization_weight;

  int pointCount() const { return static_cast<int>(stages.size()); }
  int intervalCount() const { return static_cast<int>(interval_ds.size()); }
  // Distance in s from point p to the next point (wrapping at the start line).
  double pointGap(int p) const { return p + 1 < pointCount() ? s[p + 1] - s[p] : length - s[p]; }
  double meanIntervalLength() const { return length / intervalCount(); }
};

// The default N of a scheme on a track (docs/lto.md has the convergence study behind it): Euler
// keeps the paper's N = 1000, raised for long tracks so that Delta s <= 1 m; Hermite-Simpson
// starts from Delta s = 0.3 / max |kappa| within [0.5, 3] m (1.2 m on FSG, 2.7 m on
// Spielberg) and refines where the line needs it (LtoOptions::refine).
int defaultLtoNodes(const Track& track, LtoScheme scheme);
// The same from a track's length and largest |curvature| (what the service stores as facts).
int defaultLtoNodes(double track_length_m, double max_abs_curvature_per_m, LtoScheme scheme);

// The curvature at s and the widths the LTO plans within: the track's less `inset`.
StageData stageDataAt(const Track& track, double s, double inset);

// nodes is the paper's N; the uniform grid has N + 1 intervals; inset as in LtoGrid.
LtoGrid makeLtoGrid(const Track& track, int nodes, LtoScheme scheme, double inset);

// A grid with nodes at the given s (increasing, first 0, all < track length).
LtoGrid makeLtoGridAt(const Track& track, const std::vector<double>& node_s, LtoScheme scheme,
                      double inset);
// The same over any reference path: path(s) gives the curvature and widths at s.
LtoGrid makeLtoGridAt(const std::vector<double>& node_s, double length, LtoScheme scheme,
                      const std::function<StageData(double)>& path);

// The same grid (and inset) with interval k cut into pieces[k] equal intervals (1: unchanged).
LtoGrid refineLtoGrid(const Track& track, const LtoGrid& grid, const std::vector<int>& pieces);

}  // namespace pitwall
