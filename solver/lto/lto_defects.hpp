#pragma once

// The scheme's defect equations evaluated from the points' states and rates; shared by the NLP
// (its constraint values) and by the solution check (the largest defect Ipopt left).

#include <cstddef>

#include "solver/lto/lto_grid.hpp"

namespace pitwall {

// Collocation point of `term` in interval k, wrapping past the last node to node 0 (periodicity).
inline int termPoint(const LtoGrid& grid, int k, const DefectTerm& term) {
  return (k * grid.points_per_interval + term.point) % grid.pointCount();
}

// sum_t a_t x_{p_t,i} + b_t Delta s f_i(z_{p_t}) for block `block` of interval k; z holds the
// stacked point variables, rates the stacked f = dx/ds (State::kSize per point).
inline double defectValue(const LtoGrid& grid, const DefectBlock& block, int k, int i,
                          const double* z, const double* rates) {
  double sum = 0.0;
  for (int t = 0; t < block.terms; ++t) {
    const DefectTerm& term = block.term[t];
    const auto p = static_cast<std::ptrdiff_t>(termPoint(grid, k, term));
    sum += term.state_coeff * z[p * kStageVars + i] +
           term.rate_coeff * grid.interval_ds[k] * rates[p * State::kSize + i];
  }
  return sum;
}

}  // namespace pitwall
