#pragma once

// Which entries of one collocation point's derivatives are structurally non-zero. Found once by
// evaluating the point template with AD at random points (a structural zero is zero at every
// point; a structural non-zero is zero at three random points with probability 0), so the
// pattern can never drift from the model code. Only these entries go to Ipopt, which keeps the
// KKT matrix MUMPS factorises as small as the model allows.

#include <array>
#include <utility>
#include <vector>

#include "solver/lto/lto_stage.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

struct StageSparsity {
  // Columns (point variables [x, u]) of each rate f_i = dx_i/ds, with column i always included
  // so a defect's a_t x_i term and its b_t Delta s f_i term share one entry.
  std::array<std::vector<int>, State::kSize> rate_columns;
  // (row, column) of the inequalities, rows 0 .. stageInequalityCount - 1.
  std::vector<std::pair<int, int>> inequality;
  // Columns of the energy rate (StageOutputs::energy_rate), for the energy budget's row.
  std::vector<int> energy_columns;
  // Lower triangle (row >= column) of a point's Lagrangian Hessian: cost, rates, inequalities,
  // and the energy rate when the NLP has the energy budget's row.
  std::vector<std::pair<int, int>> hessian;
};

StageSparsity detectStageSparsity(const VehicleParams& vehicle, bool energy_row);

}  // namespace pitwall
