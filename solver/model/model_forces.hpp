#pragma once

// The forces of the curvilinear bicycle model at one state, as both sets of equations give them
// (bicycle_model.hpp): the paper's model fills the first block, the car model all of it.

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
  // The steering angle at the wheels and its sine and cosine: delta itself in the paper's model
  // and without a modelled lag.
  S delta_wheel;
  S sin_delta;
  S cos_delta;
  // Axle normal loads [N]: the static F_N of the paper, or with aero and the longitudinal load
  // transfer (ModelKind::Car).
  S load_front;
  S load_rear;
  // ModelKind::Car: the load each axle's lateral transfer moves from its left to its right wheel
  // [N] (a left turn loads the right wheels), and the lateral force per unit of axle load, D times
  // the Magic Formula's shape.
  S transfer_front;
  S transfer_rear;
  S lateral_per_load_front;
  S lateral_per_load_rear;
  // ModelKind::Car: the longitudinal force of each left and right wheel (a quarter of F_M and the
  // torque vectoring's split) [N].
  S drive_left;
  S drive_right;
};

}  // namespace pitwall
