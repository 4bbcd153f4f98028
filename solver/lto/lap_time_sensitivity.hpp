#pragma once

// The lap-time value of each vehicle parameter at an LTO solution, from the solution itself.
//
// At a local optimum z*(p) of min J(z; p) s.t. g(z; p) <= / = bounds(p), with the multipliers
// (lambda, z_L, z_U) Ipopt returns, the envelope theorem gives the derivative of the optimal
// value without the derivative of the solution:
//   dJ*/dp = dL/dp at (z*, lambda*) = df/dp + lambda^T (dg/dp - d g_u/dp) + z_L^T dx_L/dp
//            - z_U^T dx_U/dp.
// The Lagrangian is a sum over the collocation points (the defects are linear in the points'
// rates, gatherRateWeights), so its parameter derivative is too: per parameter one evaluation of
// the model at every point, no new NLP solve. The model is templated over the scalar of its
// state, not of its parameters (VehicleParams holds doubles for every level), so dL/dp is taken
// by a forward difference of that closed-form sum at the fixed primal-dual point, a step of 1e-7
// of the parameter: its error (~1e-7 relative) is far below that of the multipliers themselves.
//
// J is the lap time plus the regulariser (LtoWeights), and the regulariser's share is not small
// for every parameter (motor force: 4/5 of dJ*/dp on FSG). So the lap time's own derivative is
// dT*/dp = dJ*/dp - dR*/dp, dR*/dp from one adjoint solve for all parameters
// (regularization_adjoint.hpp) whose parameter terms come from the same model passes.

#include <vector>

#include "solver/kkt/block_chain_kkt.hpp"

#include "solver/lto/lto_grid.hpp"
#include "solver/lto/lto_options.hpp"
#include "solver/lto/lto_sensitivities.hpp"
#include "solver/lto/multiplier_resampling.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// The vehicle file's keys that are physical parameters of the car (every numeric key but the
// controllers' weights, lto_weights.* and mpc_weights.*).
std::vector<std::string> physicalVehicleKeys();

// The sensitivities at the solution z (with its multipliers) of the LTO NLP that solveLto built
// for `file_vehicle` and `options` on `grid` (its last grid). Each parameter is perturbed in the
// file's car, which then goes through ltoVehicle, ltoInset and ltoSpeedLimit as in the solve.
// `analysed`: the block chain the solve factorised its KKT system with, reused by the adjoint
// (regularizationAdjoint); null to let the adjoint analyse its own.
LtoSensitivities lapTimeSensitivities(const VehicleParams& file_vehicle, const LtoOptions& options,
                                      const LtoGrid& grid, const std::vector<double>& z,
                                      const LtoMultipliers& multipliers,
                                      BlockChainKkt* analysed = nullptr);

}  // namespace pitwall
