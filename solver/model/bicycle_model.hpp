#pragma once

// The curvilinear dynamic bicycle model (paper §II-A), written once over the scalar type S so
// that the LTO, MPC-Curv and the simulator evaluate the same code with double, Jet or TapeJet.
// kappa is data: the LTO evaluates it at fixed nodes s_k and MPC-Curv fixes s over its horizon.
//
// Two sets of equations on the same state (VehicleParams::model, docs/vehicle.md "Models"):
// ModelKind::Paper is the paper's model; ModelKind::Car adds what the vehicle file's `plant`
// section describes (car_model.hpp): aero downforce and drag, quasi-static load transfer, the
// Magic Formula with E, the wheels' inertia and, for MPC-Curv, the actuators' lags.

#include <cmath>

#include "solver/model/car_model.hpp"
#include "solver/model/model_forces.hpp"
#include "solver/model/model_state.hpp"
#include "solver/model/paper_model.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// The forces of the model p.model at state x with input rates u (the car model's lagged
// actuators respond to the rates; the paper's model does not).
template <typename S>
ModelForces<S> modelForces(const VehicleParams& p, const ModelState<S>& x, const ModelInput<S>& u) {
  if (p.model == ModelKind::Car) return carForces(p, x, u);
  return paperForces(p, x);
}

template <typename S>
ModelForces<S> modelForces(const VehicleParams& p, const ModelState<S>& x) {
  return modelForces(p, x, ModelInput<S>{});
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
  const ModelForces<S> f = modelForces(p, x, u);
  const S& sin_d = f.sin_delta;
  const S& cos_d = f.cos_delta;
  ModelState<S> d;
  curvilinearPoseRates(x, kappa, d.n, d.mu);
  d.vx = (f.fx - f.fy_front * sin_d + p.mass * x.vy * x.r) / (p.mass + p.rotating_mass);
  d.vy = (f.fy_rear + f.fy_front * cos_d - p.mass * x.vx * x.r) / p.mass;
  d.r = (f.fy_front * p.lf * cos_d - f.fy_rear * p.lr + f.tv_moment) / p.yaw_inertia;
  d.delta = u.steer_rate;
  d.T = u.throttle_rate;
  return d;
}

// The body's accelerations at a measured state (its velocities and the actuators' reported
// positions, so no input rate stands between them and the forces), as a log or a state
// estimate gives them: what identification and the grip observer compare with the measured
// ones. Curvature does not enter dv_x, dv_y, dr.
inline ModelState<double> measuredStateDerivative(const VehicleParams& p, double vx, double vy,
                                                  double r, double delta, double T) {
  ModelState<double> x;
  x.vx = vx;
  x.vy = vy;
  x.r = r;
  x.delta = delta;
  x.T = T;
  return timeDerivative(p, x, ModelInput<double>{}, 0.0);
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
// The paper's model takes the tyre forces over the mass; the car model's a_x is the chassis'
// own, with the wheels' inertia taking its share of the tyre force.
template <typename S>
void bodyAccelerations(const VehicleParams& p, const ModelState<S>& x, S& ax, S& ay) {
  const ModelForces<S> f = modelForces(p, x);
  ay = (f.fy_rear + f.fy_front * f.cos_delta) / p.mass;
  if (p.model == ModelKind::Car) {
    ax = (f.fx - f.fy_front * f.sin_delta + p.mass * x.vy * x.r) / (p.mass + p.rotating_mass) -
         x.vy * x.r;
    return;
  }
  ax = (f.fx - f.fy_front * f.sin_delta) / p.mass;
}

}  // namespace pitwall
