#pragma once

#include <vector>

#include "solver/lto/lto_grid.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// The centre line driven at a curvature- and traction-limited speed profile: n = mu = v_y = 0,
// kinematic steering, yaw rate kappa v_x, throttle from the longitudinal balance. Returns the
// stacked stage variables [x_k, u_k], k = 0..N.
// grip_fraction: the share of lambda D g the guess's speed profile uses.
std::vector<double> ltoInitialGuess(const VehicleParams& vehicle, const LtoGrid& grid,
                                    double vx_max, double grip_fraction = 0.6);

// The speed profile alone (also a sanity bound for tests): v_k <= sqrt(a_lat / |kappa_k|),
// reachable forwards and backwards with a traction-limited acceleration, periodic.
std::vector<double> curvatureLimitedSpeed(const VehicleParams& vehicle, const LtoGrid& grid,
                                          double vx_max, double grip_fraction);

}  // namespace pitwall
