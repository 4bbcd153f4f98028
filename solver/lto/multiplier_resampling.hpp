#pragma once

// Ipopt's multipliers at a solution carried onto a refined grid, so that the refined NLP starts
// near its own optimum in the dual variables too (a warm start), not only in the primal ones.
//
// What is continuous in s is not the multipliers themselves but densities: every term a point
// contributes to the Lagrangian's stationarity (its share of the lap time, of f in the Simpson
// row) is proportional to the point's quadrature weight w_p, so a bound or track/friction
// multiplier over w_p is a density; a defect row whose own state enters with coefficient 1 at the
// next node (Simpson, Euler) has the costate as its multiplier, one anchored at the midpoint
// balances O(Delta s) terms there, so its multiplier over Delta s is the density. Each density is
// interpolated linearly and periodically in s and scaled back on the new grid.

#include <vector>

#include "solver/lto/lto_grid.hpp"

namespace pitwall {

// In Ipopt's order for the LTO NLP (lto_nlp.hpp): per variable, per constraint row.
struct LtoMultipliers {
  std::vector<double> z_lower;
  std::vector<double> z_upper;
  std::vector<double> lambda;  // the rows of the intervals (lto_nlp.hpp)
  // The energy budget's row, the NLP's last when it has one (LtoOptions::energy_per_lap_kwh):
  // d(objective)/d(budget) = -energy [s/kWh]. 0 without a budget.
  double energy = 0.0;
};

// The multipliers `m` of a solution on `from`, resampled onto `to` (same scheme and length);
// `inequalities` rows per point (stageInequalityCount of the model).
LtoMultipliers resampleMultipliers(const LtoGrid& from, const LtoMultipliers& m, const LtoGrid& to,
                                   int inequalities);

}  // namespace pitwall
