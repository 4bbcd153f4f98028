#pragma once

// The car model's forces (ModelKind::Car): the paper's bicycle on the car the vehicle file
// describes, with every deterministic term of its `plant` section (docs/vehicle.md "Models"):
//
//   - aero: downforce c_down v_x^2, shared by the axles by aero_balance_front, and drag
//     c_drag v_x^2 (plant.drag_coefficient) with the rolling resistance C_r0;
//   - quasi-static longitudinal load transfer m a_x h / L from the front axle to the rear, a_x the
//     chassis' acceleration, which itself depends on the front load through the front tyre's
//     share of the drag (F_y,F sin delta): the loads and a_x are solved together in closed form;
//   - the Magic Formula with E, F_y = F_z D sin(C atan(B a - E (B a - atan(B a)))) per axle on
//     its own load;
//   - lateral load transfer m a_y h / w per axle, shared as the static loads (as the simulator's
//     `full` plant shares it): it moves load from the inner wheel to the outer one, which leaves
//     the inner wheel less grip for its quarter of the motor force (frictionRows in
//     constraints.hpp); the axle's lateral force, linear in the wheel loads, does not change;
//   - with CarFriction::PerWheel (vehicle_params.hpp) each wheel's longitudinal force takes its
//     share of the wheel's lateral force (combinedSlipLoad below); PerAxle leaves the pure slip
//     force and the axle's friction row bounds the combination;
//   - the wheels' rotational inertia, the mass m_rot = n I_w / r^2 on v_x (VehicleParams::
//     rotating_mass, set by withModel);
//   - the actuators' first-order lags where a level resolves them (VehicleParams::
//     model_steering_lag, model_motor_lag: MPC-Curv): the wheels follow the commanded ramp
//     delta + t d(delta)/dt a lag tau behind, delta_wheel = delta - tau d(delta)/dt (and the same
//     for the motor's T). The rates are the model's inputs, so the forces take them too.
//
// The slip angles are the paper's, from the body's velocity at each axle. Written over the scalar
// type like the rest of the model: one evaluation, no iteration, smooth in the state and inputs.

#include <cmath>
#include <cstdlib>

#include "solver/model/jet.hpp"
#include "solver/model/magic_formula.hpp"
#include "solver/model/model_forces.hpp"
#include "solver/model/model_state.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// Combined slip on a wheel with normal load fz that also carries the longitudinal force fx: the
// lateral force it gives is fz mu(alpha) sqrt(1 - (fx / (|D| fz))^2) (the friction ellipse as
// physics, as the simulator's `full` plant has it); this returns fz sqrt(1 - u^2), the load the
// lateral force sees. Past u^2 = 0.9 (a wheel about to spin or lock, beyond any friction row of
// the model) sqrt(1 - u^2) continues as sqrt(0.1) / (1 + 5 (u^2 - 0.9)), with the same value and
// slope, so an optimiser's iterate out there still has finite, smooth forces. A wheel without
// load carries nothing.
template <typename S>
S combinedSlipLoad(const S& fx, const S& fz, double grip) {
  using std::sqrt;
  constexpr double kKnee = 0.9;
  constexpr double kKneeRoot = 0.31622776601683794;           // sqrt(1 - kKnee)
  constexpr double kKneeSlope = 0.5 / kKneeRoot / kKneeRoot;  // -d/dq sqrt(1 - q) / sqrt(1 - q)
  if (!(valueOf(fz) > 0.0)) return S(0.0);
  const S used = fx / (grip * fz);
  const S q = used * used;
  if (valueOf(q) <= kKnee) return fz * sqrt(1.0 - q);
  return fz * (kKneeRoot / (1.0 + kKneeSlope * (q - kKnee)));
}

template <typename S>
ModelForces<S> carForces(const VehicleParams& p, const ModelState<S>& x, const ModelInput<S>& u) {
  using std::atan;
  using std::cos;
  using std::sin;
  using std::tan;
  const PlantParams& c = p.plant;
  ModelForces<S> f;
  f.delta_wheel =
      p.model_steering_lag != 0.0 ? x.delta - p.model_steering_lag * u.steer_rate : x.delta;
  const S throttle = p.model_motor_lag != 0.0 ? x.T - p.model_motor_lag * u.throttle_rate : x.T;
  f.sin_delta = sin(f.delta_wheel);
  f.cos_delta = cos(f.delta_wheel);
  f.alpha_front = atan((x.vy + p.lf * x.r) / x.vx) - f.delta_wheel;
  f.alpha_rear = atan((x.vy - p.lr * x.r) / x.vx);
  f.lateral_per_load_front = magicFormulaPerLoad(p.tire_front, c.tire_E, f.alpha_front);
  f.lateral_per_load_rear = magicFormulaPerLoad(p.tire_rear, c.tire_E, f.alpha_rear);
  f.motor_force = p.motor_force * throttle;
  const S speed2 = x.vx * x.vx;
  f.fx = f.motor_force - p.rolling_resistance - c.drag_coefficient * speed2;

  const double wheelbase = p.wheelbase();
  const double m_eff = p.mass + p.rotating_mass;
  const S downforce = c.downforce_coefficient * speed2;
  const S aero_front = p.normalLoadFront() + c.aero_balance_front * downforce;
  const S aero_rear = p.normalLoadRear() + (1.0 - c.aero_balance_front) * downforce;
  // a_x = dv_x/dt - v_y r = g - F_z,F mu_F sin(delta) / m_eff, with g everything but the front
  // tyre's share; F_z,F = aero_front - k a_x. Both linear in F_z,F: solved at once. The
  // denominator is 1 - k mu_F sin(delta) / m_eff >= 1 - 0.16 * 1.6 * 0.45 for the default car.
  const double k = p.mass * c.cog_height / wheelbase;  // load moved per m/s^2 [kg]
  const S rest = (f.fx + p.mass * x.vy * x.r) / m_eff - x.vy * x.r;
  const S front_drag_per_load = f.lateral_per_load_front * f.sin_delta / m_eff;
  f.load_front = (aero_front - k * rest) / (1.0 - k * front_drag_per_load);
  const S ax = rest - f.load_front * front_drag_per_load;
  f.load_rear = aero_rear + k * ax;
  f.fy_front = f.load_front * f.lateral_per_load_front;
  f.fy_rear = f.load_rear * f.lateral_per_load_rear;

  const S ay = (f.fy_rear + f.fy_front * f.cos_delta) / p.mass;
  const S transfer = (p.mass * c.cog_height / c.track_width) * ay;
  f.transfer_front = (p.lr / wheelbase) * transfer;
  f.transfer_rear = (p.lf / wheelbase) * transfer;

  const S yaw_rate_target = tan(f.delta_wheel) * x.vx / wheelbase;
  f.tv_moment = p.torque_vectoring_gain * (yaw_rate_target - x.r);
  // Each wheel's motor takes a quarter of F_M, and the torque vectoring's moment is the
  // left/right split M_tv / (2 w) of those forces (the right wheels push a left turn).
  const S split = f.tv_moment / (2.0 * c.track_width);
  const S quarter = 0.25 * f.motor_force;
  f.drive_left = quarter - split;
  f.drive_right = quarter + split;
  if (p.car_friction == CarFriction::PerAxle) return f;
  const S half_front = 0.5 * f.load_front;
  const S half_rear = 0.5 * f.load_rear;
  const double grip_front = std::abs(p.tire_front.D);
  const double grip_rear = std::abs(p.tire_rear.D);
  f.fy_front = f.lateral_per_load_front *
               (combinedSlipLoad(f.drive_left, half_front - f.transfer_front, grip_front) +
                combinedSlipLoad(f.drive_right, half_front + f.transfer_front, grip_front));
  f.fy_rear = f.lateral_per_load_rear *
              (combinedSlipLoad(f.drive_left, half_rear - f.transfer_rear, grip_rear) +
               combinedSlipLoad(f.drive_right, half_rear + f.transfer_rear, grip_rear));
  return f;
}

}  // namespace pitwall
