#pragma once

// Which entries of one LTO stage's Jacobian and Hessian are structurally non-zero. Found once by
// evaluating the stage template with AD at random points (a structural zero is zero at every
// point; a structural non-zero is zero at three random points with probability 0), so the
// pattern can never drift from the model code. Only these entries go to Ipopt, which keeps the
// KKT matrix MUMPS factorises as small as the model allows.

#include <utility>
#include <vector>

#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

struct StageSparsity {
  // (row, column) within the stage; rows 0..6 are the defects (their -I on x_k included),
  // rows 7..12 the inequalities; columns are the stage variables [x_k, u_k].
  std::vector<std::pair<int, int>> jacobian;
  // Lower triangle (row >= column) of the stage Lagrangian's Hessian.
  std::vector<std::pair<int, int>> hessian;
};

StageSparsity detectStageSparsity(const VehicleParams& vehicle);

}  // namespace pitwall
