#pragma once

// The paper's curvilinear dynamic bicycle model (§II-A), written once over the scalar type S so
// that the LTO, MPC-Curv and the simulator evaluate the same code with double, Jet or HessianJet.
// kappa is data: the LTO evaluates it at fixed nodes s_k and MPC-Curv fixes s over its horizon.

#include <cmath>

#include "solver/model/model_state.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

template <typename S>
struct ModelForces {
  S alpha_front;  // slip angles [rad]
  S alpha_rear;
  S fy_front;  // lateral tyre forces [N]
  S fy_rear;
  S motor_force;  // F_M = C_m T [N]
  S fx;           // F_x = F_M - C_r0 - C_r2 v_x^2 [N]
  S tv_moment;    // M_tv = p_tv (r_t - r) [N m]
};

template <typename S>
ModelForces<S> modelForces(const VehicleParams& p, const ModelState<S>& x) {
  using std::atan;
  using std::sin;
  using std::tan;
  ModelForces<S> f;
  // With alpha_F = atan((v_y + l_F r)/v_x) - delta a left turn has alpha_F < 0; C < 0 in the
  // parameters makes the force positive (DESIGN.md).
  f.alpha_front = atan((x.vy + p.lf * x.r) / x.vx) - x.delta;
  f.alpha_rear = atan((x.vy - p.lr * x.r) / x.vx);
  const TireParams& tf = p.tire_front;
  const TireParams& tr = p.tire_rear;
  f.fy_front = (p.normalLoadFront() * tf.D) * sin(tf.C * atan(tf.B * f.alpha_front));
  f.fy_rear = (p.normalLoadRear() * tr.D) * sin(tr.C * atan(tr.B * f.alpha_rear));
  f.motor_force = p.motor_force * x.T;
  f.fx = f.motor_force - p.rolling_resistance - p.drag_coefficient * x.vx * x.vx;
  const S yaw_rate_target = tan(x.delta) * x.vx / p.wheelbase();
  f.tv_moment = p.torque_vectoring_gain * (yaw_rate_target - x.r);
  return f;
}

// s-dot: rate of progress along the reference path.
template <typename S>
S progressRate(const ModelState<S>& x, double kappa) {
  using std::cos;
  using std::sin;
  return (x.vx * cos(x.mu) - x.vy * sin(x.mu)) / (1.0 - x.n * kappa);
}

// The pose rows of the curvilinear model, dn/dt and dmu/dt: kinematics only, valid at any speed
// and the same for every model of the body on this state.
template <typename S>
void curvilinearPoseRates(const ModelState<S>& x, double kappa, S& n_rate, S& mu_rate) {
  using std::cos;
  using std::sin;
  n_rate = x.vx * sin(x.mu) + x.vy * cos(x.mu);
  mu_rate = x.r - kappa * progressRate(x, kappa);
}

// f_t^c without the s row (which is progressRate).
template <typename S>
ModelState<S> timeDerivative(const VehicleParams& p, const ModelState<S>& x, const ModelInput<S>& u,
                             double kappa) {
  using std::cos;
  using std::sin;
  const ModelForces<S> f = modelForces(p, x);
  const S sin_d = sin(x.delta);
  const S cos_d = cos(x.delta);
  ModelState<S> d;
  curvilinearPoseRates(x, kappa, d.n, d.mu);
  d.vx = (f.fx - f.fy_front * sin_d + p.mass * x.vy * x.r) / (p.mass + p.rotating_mass);
  d.vy = (f.fy_rear + f.fy_front * cos_d - p.mass * x.vx * x.r) / p.mass;
  d.r = (f.fy_front * p.lf * cos_d - f.fy_rear * p.lr + f.tv_moment) / p.yaw_inertia;
  d.delta = u.steer_rate;
  d.T = u.throttle_rate;
  return d;
}

// f_s^c = f_t^c / s-dot (paper eq. spatialdomain): derivative with respect to progress s.
template <typename S>
ModelState<S> spaceDerivative(const VehicleParams& p, const ModelState<S>& x,
                              const ModelInput<S>& u, double kappa) {
  const ModelState<S> d = timeDerivative(p, x, u, kappa);
  const S inv_sdot = 1.0 / progressRate(x, kappa);
  return {d.n * inv_sdot, d.mu * inv_sdot,    d.vx * inv_sdot, d.vy * inv_sdot,
          d.r * inv_sdot, d.delta * inv_sdot, d.T * inv_sdot};
}

// Body-frame accelerations a_x = dv_x/dt - v_y r, a_y = dv_y/dt + v_x r (what a GG plot shows).
template <typename S>
void bodyAccelerations(const VehicleParams& p, const ModelState<S>& x, S& ax, S& ay) {
  const ModelForces<S> f = modelForces(p, x);
  using std::cos;
  using std::sin;
  ax = (f.fx - f.fy_front * sin(x.delta)) / p.mass;
  ay = (f.fy_rear + f.fy_front * cos(x.delta)) / p.mass;
}

}  // namespace pitwall
