#pragma once

// The model constraints (§II-B), templated like the model.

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
// The same rows with the front corners front_half_length ahead of the centre and the rear ones
// rear_half_length behind it: [0] front left, [1] rear left, [2] rear right, [3] front right.
// MPC-Curv moves the rear corners to the rear axle in the rolling car (rearHalfLength there).
// Each half length is a double or the scalar type (the rolling car's rear one depends on v_x).
template <typename S, typename Front, typename Rear>
std::array<S, 4> bodyCornerRows(const VehicleParams& p, const ModelState<S>& x,
                                const Front& front_half_length, const Rear& rear_half_length) {
  using std::cos;
  using std::sin;
  const S sin_mu = sin(x.mu);
  const S front = front_half_length * sin_mu;
  const S rear = rear_half_length * sin_mu;
  const S across = (0.5 * p.car_width) * cos(x.mu);
  return {x.n + front + across, x.n - rear + across, -x.n + rear + across, -x.n - front + across};
}

template <typename S>
std::array<S, 4> trackConstraints(const VehicleParams& p, const ModelState<S>& x) {
  const double half_length = 0.5 * p.car_length;
  return bodyCornerRows(p, x, half_length, half_length);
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

// The friction rows of the model p.model, each normalised so the bound is 1:
//   ModelKind::Paper: the ellipse per axle above, [0] front, [1] rear;
//   ModelKind::Car: the ellipse of each wheel on its own load, its motor's force (a quarter of
//     F_M and the torque vectoring's split, ModelForces::drive_left/right) against the lateral
//     force of pure slip the wheel would carry, F_z,w D sin(...):
//       (rho_long F_x,w / (lambda |D| F_z,w))^2 + (D sin(...) / (lambda |D|))^2 <= 1,
//     [0] front left, [1] front right, [2] rear left, [3] rear right. The lateral usage is the
//     same on both wheels of an axle (the force goes with the load), the longitudinal one is
//     larger on the wheel the lateral transfer unloads: that wheel binds first. With no
//     transfer and no split a wheel's row is its axle's row of the paper's form.
//   ModelKind::Car with CarFriction::PerAxle: the ellipse of each axle on the axle's load,
//       (rho_long F_x,axle / (lambda |D| F_z,axle))^2 + (D sin(...) / (lambda |D|))^2 <= 1,
//     F_x,axle the axle's half of F_M, [0] front, [1] rear: the paper's row on the car's loads.
constexpr int kMaxFrictionRows = 4;
inline int frictionRowCount(const VehicleParams& p) {
  return p.model == ModelKind::Car && p.car_friction == CarFriction::PerWheel
             ? 4
             : kFrictionConstraints;
}

template <typename S>
std::array<S, kMaxFrictionRows> frictionRows(const VehicleParams& p, const ModelForces<S>& f) {
  if (p.model != ModelKind::Car) {
    const std::array<S, 2> axle = frictionEllipse(p, f);
    return {axle[0], axle[1], S(0.0), S(0.0)};
  }
  const double grip_front = p.ellipse_scale * std::abs(p.tire_front.D);
  const double grip_rear = p.ellipse_scale * std::abs(p.tire_rear.D);
  const S left = p.ellipse_long_weight * f.drive_left;
  const S right = p.ellipse_long_weight * f.drive_right;
  const S lateral_front = f.lateral_per_load_front / grip_front;
  const S lateral_rear = f.lateral_per_load_rear / grip_rear;
  const S lat_front2 = lateral_front * lateral_front;
  const S lat_rear2 = lateral_rear * lateral_rear;
  if (p.car_friction == CarFriction::PerAxle) {
    const S axle = left + right;
    const S long_front = axle / (grip_front * f.load_front);
    const S long_rear = axle / (grip_rear * f.load_rear);
    return {long_front * long_front + lat_front2, long_rear * long_rear + lat_rear2, S(0.0),
            S(0.0)};
  }
  const S half_front = 0.5 * f.load_front;
  const S half_rear = 0.5 * f.load_rear;
  const S long_fl = left / (grip_front * (half_front - f.transfer_front));
  const S long_fr = right / (grip_front * (half_front + f.transfer_front));
  const S long_rl = left / (grip_rear * (half_rear - f.transfer_rear));
  const S long_rr = right / (grip_rear * (half_rear + f.transfer_rear));
  return {long_fl * long_fl + lat_front2, long_fr * long_fr + lat_front2,
          long_rl * long_rl + lat_rear2, long_rr * long_rr + lat_rear2};
}

// beta_dyn - beta_kin, the argument of the slip-angle regulariser B(x) = q_beta (.)^2.
template <typename S>
S sideslipMismatch(const VehicleParams& p, const ModelState<S>& x) {
  using std::atan;
  return atan(x.vy / x.vx) - atan(x.delta * (p.lr / p.wheelbase()));
}

}  // namespace pitwall
