#pragma once

// The paper's model constraints (§II-B), templated like the model.

#include <array>
#include <cmath>

#include "solver/model/bicycle_model.hpp"

namespace pitwall {

// Track constraints X_Track. The car's farthest corner from the path lies at
// n ± (L_c/2)|sin mu| + (W_c/2) cos mu. |sin mu| is split into its two smooth branches, so each
// side gives two constraints and Ipopt never sees the kink at mu = 0:
//   [0], [1]:  n ± (L_c/2) sin mu + (W_c/2) cos mu <= N_L(s)
//   [2], [3]: -n ± (L_c/2) sin mu + (W_c/2) cos mu <= N_R(s)
// (The paper prints "n - L_c/2 sin|mu|" on the left side; with a minus a yawed car could put a
// corner over the edge, so we use the geometric extent on both sides.)
template <typename S>
std::array<S, 4> trackConstraints(const VehicleParams& p, const ModelState<S>& x) {
  using std::cos;
  using std::sin;
  const S along = (0.5 * p.car_length) * sin(x.mu);
  const S across = (0.5 * p.car_width) * cos(x.mu);
  return {x.n + along + across, x.n - along + across, -x.n + along + across, -x.n - along + across};
}
constexpr int kTrackConstraints = 4;

// Friction ellipse X_FE per axle, normalised so the bound is 1:
//   ((rho_long F_M/2)^2 + F_y^2) / (lambda D F_N)^2 <= 1;   [0] front, [1] rear.
template <typename S>
std::array<S, 2> frictionEllipse(const VehicleParams& p, const ModelForces<S>& f) {
  const S long_share = (0.5 * p.ellipse_long_weight) * f.motor_force;
  const double cap_front = p.ellipse_scale * p.tire_front.D * p.normalLoadFront();
  const double cap_rear = p.ellipse_scale * p.tire_rear.D * p.normalLoadRear();
  return {(long_share * long_share + f.fy_front * f.fy_front) / (cap_front * cap_front),
          (long_share * long_share + f.fy_rear * f.fy_rear) / (cap_rear * cap_rear)};
}
constexpr int kFrictionConstraints = 2;

// beta_dyn - beta_kin, the argument of the slip-angle regulariser B(x) = q_beta (.)^2.
template <typename S>
S sideslipMismatch(const VehicleParams& p, const ModelState<S>& x) {
  using std::atan;
  return atan(x.vy / x.vx) - atan(x.delta * (p.lr / p.wheelbase()));
}

}  // namespace pitwall
