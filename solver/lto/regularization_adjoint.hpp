#pragma once

// The adjoint that turns the envelope theorem's dJ*/dp into d(lap time)/dp.
//
// J = T + R (lap time and regulariser), so dT*/dp = dJ*/dp - dR*/dp with dR*/dp = grad R .
// dz*/dp. The solution's sensitivity dz*/dp solves K dz = -dF/dp, K the KKT matrix at the
// solution and F the KKT residual; one adjoint solve K w = [grad_x R; 0] gives all parameters at
// once: dR*/dp = -w^T dF/dp. K is the system Ipopt itself factorises, in its own order
// [x, s, y_c, y_d] (lto_kkt_layout.hpp), at the final iterate: the Hessian of the Lagrangian, the
// Jacobian, and the barrier terms Sigma_x = z_L/(x - x_L) + z_U/(x_U - x) and Sigma_s = y_d/(u - s)
// of the bounds and the inequality slacks. At the small final barrier parameter an active bound
// has a huge Sigma (its variable moves with the bound), an inactive one a tiny Sigma (it is
// free): the system is the active-set sensitivity system without choosing an active set (the
// approach of sIPOPT, Pirnay, Lopez-Negrete and Biegler 2012). The block-chain solver
// (solver/kkt/) factorises it as it does Ipopt's.

#include <optional>
#include <vector>

#include "solver/kkt/block_chain_kkt.hpp"
#include "solver/lto/lto_grid.hpp"
#include "solver/lto/multiplier_resampling.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

struct RegularizationAdjoint {
  // w in Ipopt's order, split: per variable, per inequality row (slack and its multiplier),
  // per equality row.
  std::vector<double> x;
  std::vector<double> slack;
  std::vector<double> equality;
  std::vector<double> inequality;
  // The barrier diagonals of the variables' bounds and of the inequality rows' slacks, as K
  // holds them; dF/dp of a bound b(p) is -Sigma db/dp.
  std::vector<double> sigma_lower;
  std::vector<double> sigma_upper;
  std::vector<double> sigma_slack;
  // The regularisation K needed to factorise with the inertia of a local minimum (0 and 0 for a
  // regular solution): +delta_x on the variables, -delta_c on the multipliers.
  double delta_x = 0.0;
  double delta_c = 0.0;
  // A regularised solve's refinement against K itself: the steps it took, and K's residual
  // ||b - K w|| / ||b|| after them (0 and 0 for a regular solution: no refinement).
  int refinements = 0;
  double residual = 0.0;
  // Rows over the whole lap (an energy budget: 1), the last entries of slack, inequality and
  // sigma_slack, after every interval's rows.
  int lap_rows = 0;
};

// The adjoint at the solution z (multipliers m) of the LTO NLP for `vehicle` (the LTO's car,
// ltoVehicle) on `grid` with speed limit vx_max; nullopt when K, even regularised as Ipopt does,
// is singular or its inertia is not that of a strict local minimum (n + m_d positive, m_c + m_d
// negative eigenvalues): then the regulariser's share is not removed. With an energy budget
// (energy_budget_kwh) K carries the budget's row, and its slack and multiplier are the border of a
// bordered chain (bordered_kkt.hpp), as in the solve's own factorisations. `analysed`: the block
// chain of the solve's own K (the same layout, Ipopt's pattern), whose analysis and storage then
// factorise K here (BlockChainKkt::mapPattern) instead of a new analysis; null, or a pattern that
// does not fit it, and K gets its own (always with a budget).
std::optional<RegularizationAdjoint> regularizationAdjoint(const VehicleParams& vehicle,
                                                           const LtoGrid& grid, double vx_max,
                                                           const std::vector<double>& z,
                                                           const LtoMultipliers& m,
                                                           std::optional<double> energy_budget_kwh,
                                                           BlockChainKkt* analysed = nullptr);

}  // namespace pitwall
