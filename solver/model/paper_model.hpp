#pragma once

// The paper's forces (§II-A): static axle loads F_N = l_R/(l_F+l_R) m g and l_F/(l_F+l_R) m g,
// the simplified Pacejka F_y = F_N D sin(C atan(B alpha)), F_x = C_m T - C_r0 - C_r2 v_x^2.

#include <cmath>

#include "solver/model/model_forces.hpp"
#include "solver/model/model_state.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// The paper's forces (static loads, the simplified Pacejka without E, no lag).
template <typename S>
ModelForces<S> paperForces(const VehicleParams& p, const ModelState<S>& x) {
  using std::atan;
  using std::cos;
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
  f.delta_wheel = x.delta;
  f.sin_delta = sin(x.delta);
  f.cos_delta = cos(x.delta);
  f.load_front = p.normalLoadFront();
  f.load_rear = p.normalLoadRear();
  return f;
}

}  // namespace pitwall
