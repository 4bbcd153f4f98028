#pragma once

// The scheme's defect equations evaluated from the points' states and rates; shared by the NLP
// (its constraint values) and by the solution check (the largest defect Ipopt left).

#include <algorithm>
#include <cstddef>
#include <vector>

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

// The NLP's rows per interval (lto_nlp.hpp): the defect blocks, then `inequalities` rows for
// each of the interval's points.
inline int ltoRowsPerInterval(const SchemeTable& table, int inequalities) {
  return table.defect_blocks * State::kSize + table.points_per_interval * inequalities;
}

// The multiplier weight of each point's rates in the Lagrangian: the defects are linear in the
// rates, so lambda^T (defects) = sum_p sum_i W_p,i f_i(z_p) + (terms free of the rates), with
// W_p,i = sum over the defect terms on p of b_t Delta s lambda_row. A point's rates enter the
// defects of its own interval and of the one before. `weights` gets State::kSize per point.
inline void gatherRateWeights(const LtoGrid& grid, const SchemeTable& table, int rows_per_interval,
                              const double* lambda, std::vector<double>& weights) {
  weights.assign(static_cast<std::size_t>(grid.pointCount()) * State::kSize, 0.0);
  for (int k = 0; k < grid.intervalCount(); ++k) {
    const double* lk = lambda + static_cast<std::ptrdiff_t>(k) * rows_per_interval;
    for (int d = 0; d < table.defect_blocks; ++d) {
      const DefectBlock& block = table.block[d];
      for (int t = 0; t < block.terms; ++t) {
        const DefectTerm& term = block.term[t];
        if (term.rate_coeff == 0.0) continue;
        const auto p = static_cast<std::size_t>(termPoint(grid, k, term));
        const double b = term.rate_coeff * grid.interval_ds[k];
        for (int i = 0; i < State::kSize; ++i) {
          weights[p * State::kSize + static_cast<std::size_t>(i)] += b * lk[d * State::kSize + i];
        }
      }
    }
  }
}

}  // namespace pitwall
