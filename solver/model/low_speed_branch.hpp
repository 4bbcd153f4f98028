#pragma once

// A low-speed branch for a time-domain model whose tyre forces divide by v_x (slip angles
// atan(./v_x)): without it a car on the grid (v_x = 0) has no defined derivative, and below a few
// m/s the lateral dynamics are so stiff (about 270/v_x per second for the default car) that the
// MPC's 25 ms RK4 steps blow up. Below v_kinematic the car is a kinematic bicycle; above
// v_dynamic it is the dynamic model unchanged (bit for bit); in between the two are blended with a
// smoothstep in v_x, so the derivatives, and the MPC's linearisation, stay continuous.
//
// The kinematic bicycle on the curvilinear state (n, mu, v_x, v_y, r, delta, T):
//   - n and mu: the pose kinematics (curvilinearPoseRates), exact at any speed;
//   - v_x: the dynamic model's own dv_x/dt on the rolling state (v_y, r those of the kinematic
//     bicycle, so no tyre slips) at v_x floored at v_kinematic; a deceleration fades out linearly
//     below v_kinematic, so braking (or rolling resistance) stops a car but never reverses it;
//   - r and v_y: the kinematic bicycle's r_k = v_x tan(delta) / L and v_y,k = l_R r_k, followed
//     with their own rate of change plus a relaxation of `relaxation_s` towards them (a state
//     that is not rolling, e.g. a measured yaw rate at standstill, returns to it).
// The dynamic model is any callable f(x, u, kappa) -> ModelState (the paper's timeDerivative by
// default), so a richer model of the body keeps the same start logic.

#include <algorithm>
#include <cmath>

#include "solver/model/bicycle_model.hpp"
#include "solver/model/jet.hpp"
#include "solver/model/model_state.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

struct LowSpeedBranch {
  double v_kinematic = 1.0;    // at and below: the kinematic bicycle only [m/s]
  double v_dynamic = 4.0;      // at and above: the dynamic model only [m/s]
  double relaxation_s = 0.05;  // of v_y and r towards the rolling car's [s]
};

// The branch of a vehicle: kinematic up to its slip-angle floor v_x,min (at least 0.5 m/s),
// dynamic from 3 m/s above it. At 3 m/s over the floor the default car's lateral eigenvalues
// times the MPC's 25 ms stay below 1.8, well inside RK4's stable range (2.78).
inline LowSpeedBranch lowSpeedBranchOf(const VehicleParams& p) {
  LowSpeedBranch b;
  b.v_kinematic = std::max(p.vx_min, 0.5);
  b.v_dynamic = b.v_kinematic + 3.0;
  return b;
}

namespace low_speed {

// The weight of the dynamic model at v: 0 up to v_kinematic, 1 from v_dynamic, C1 smoothstep
// between.
template <typename S>
S dynamicWeight(const LowSpeedBranch& b, const S& v) {
  const double value = valueOf(v);
  if (value <= b.v_kinematic) return S(0.0);
  if (value >= b.v_dynamic) return S(1.0);
  const S t = (v - b.v_kinematic) / (b.v_dynamic - b.v_kinematic);
  return t * t * (3.0 - 2.0 * t);
}

template <typename S>
S floored(const S& v, double floor) {
  return valueOf(v) < floor ? S(floor) : v;
}

// The kinematic bicycle's yaw rate and lateral velocity at speed v.
template <typename S>
void rollingLateral(const VehicleParams& p, const S& v, const S& delta, S& vy, S& r) {
  using std::tan;
  r = v * tan(delta) / p.wheelbase();
  vy = p.lr * r;
}

}  // namespace low_speed

// The state at which to evaluate what depends on the tyre forces (friction rows, the sideslip
// cost) below v_dynamic: v_x floored at v_kinematic and v_y, r blended towards the rolling car's
// with the dynamic weight, so a car at standstill uses none of its grip. Above v_dynamic: x.
template <typename S>
ModelState<S> lowSpeedEvaluationState(const VehicleParams& p, const LowSpeedBranch& b,
                                      const ModelState<S>& x) {
  if (valueOf(x.vx) >= b.v_dynamic) return x;
  const S weight = low_speed::dynamicWeight(b, x.vx);
  ModelState<S> e = x;
  e.vx = low_speed::floored(x.vx, b.v_kinematic);
  S vy_roll, r_roll;
  low_speed::rollingLateral(p, e.vx, x.delta, vy_roll, r_roll);
  e.vy = weight * x.vy + (1.0 - weight) * vy_roll;
  e.r = weight * x.r + (1.0 - weight) * r_roll;
  return e;
}

// d/dt of the state with the low-speed branch around `dynamic` (see the top of this file).
template <typename S, typename Dynamic>
ModelState<S> lowSpeedTimeDerivative(const VehicleParams& p, const LowSpeedBranch& b,
                                     const ModelState<S>& x, const ModelInput<S>& u, double kappa,
                                     const Dynamic& dynamic) {
  using std::cos;
  using std::tan;
  if (valueOf(x.vx) >= b.v_dynamic) return dynamic(x, u, kappa);

  // v_x of the rolling car, at a speed where the model is defined.
  ModelState<S> rolling = x;
  rolling.vx = low_speed::floored(x.vx, b.v_kinematic);
  low_speed::rollingLateral(p, rolling.vx, x.delta, rolling.vy, rolling.r);
  S vx_rate = dynamic(rolling, u, kappa).vx;
  if (valueOf(vx_rate) < 0.0 && valueOf(x.vx) < b.v_kinematic) {
    vx_rate = valueOf(x.vx) > 0.0 ? vx_rate * (x.vx / b.v_kinematic) : S(0.0);
  }
  S vy_kin, r_kin;
  low_speed::rollingLateral(p, x.vx, x.delta, vy_kin, r_kin);
  const S sec2 = 1.0 + tan(x.delta) * tan(x.delta);
  const S r_kin_rate = (vx_rate * tan(x.delta) + x.vx * sec2 * u.steer_rate) / p.wheelbase();

  ModelState<S> d;
  curvilinearPoseRates(x, kappa, d.n, d.mu);
  d.vx = vx_rate;
  d.r = r_kin_rate + (r_kin - x.r) / b.relaxation_s;
  d.vy = p.lr * r_kin_rate + (vy_kin - x.vy) / b.relaxation_s;
  d.delta = u.steer_rate;
  d.T = u.throttle_rate;

  const S weight = low_speed::dynamicWeight(b, x.vx);
  if (valueOf(weight) > 0.0) {
    const ModelState<S> f = dynamic(x, u, kappa);
    d.vx = weight * f.vx + (1.0 - weight) * d.vx;
    d.vy = weight * f.vy + (1.0 - weight) * d.vy;
    d.r = weight * f.r + (1.0 - weight) * d.r;
  }
  return d;
}

// The paper's model with the low-speed branch.
template <typename S>
ModelState<S> lowSpeedTimeDerivative(const VehicleParams& p, const LowSpeedBranch& b,
                                     const ModelState<S>& x, const ModelInput<S>& u, double kappa) {
  return lowSpeedTimeDerivative(p, b, x, u, kappa,
                                [&p](const ModelState<S>& z, const ModelInput<S>& v, double k) {
                                  return timeDerivative(p, z, v, k);
                                });
}

}  // namespace pitwall
