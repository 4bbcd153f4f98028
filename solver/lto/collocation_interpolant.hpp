#pragma once

// The trajectory a collocation solution describes between its points. On a Hermite-Simpson
// interval the states follow the quintic that matches the collocated states and the model's
// rates f = dx/ds at the node, the midpoint and the next node (exact at all three, and accurate
// to O(h^4) in the second derivative that sets the line's curvature; the cubic Hermite-Simpson
// collocates is only O(h) there), the inputs the quadratic through their three values. Forward
// Euler has no interpolant beyond its nodes: a point between them takes the left node's values.

#include <array>
#include <vector>

#include "solver/lto/lto_grid.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

using PointVars = std::array<double, kStageVars>;

class CollocationInterpolant {
 public:
  CollocationInterpolant(const VehicleParams& vehicle, const LtoGrid& grid,
                         const std::vector<double>& z);

  // The point variables at s in interval k (grid node s_k <= s <= s_{k+1}).
  PointVars at(int k, double s) const;
  // The same with the interval found from s (0 <= s < the grid's length).
  PointVars at(double s) const;
  // The interval that holds s.
  int intervalAt(double s) const;

  const PointVars& point(int p) const { return vars_[p]; }
  // 1 / s-dot at point p [s/m].
  double timeRate(int p) const { return time_rate_[p]; }
  // Time from interval k's start to s, by integrating the quadratic through 1 / s-dot.
  double timeWithin(int k, double s) const;

 private:
  const LtoGrid& grid_;
  std::vector<PointVars> vars_;
  std::vector<std::array<double, State::kSize>> rate_;
  std::vector<double> time_rate_;
};

}  // namespace pitwall
