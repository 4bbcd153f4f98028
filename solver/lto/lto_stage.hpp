#pragma once

// One collocation point of the LTO NLP (paper eq. LTO), over its variables z_p = [x_p (7), u_p
// (2)]. Templated so the same code yields values (double), Jacobians (Jet) and Hessians
// (HessianJet).

#include <array>

#include "solver/model/bicycle_model.hpp"
#include "solver/model/constraints.hpp"
#include "solver/model/powertrain.hpp"

namespace pitwall {

constexpr int kStageVars = State::kSize + Input::kSize;  // 9
// The inequality rows of a point: the 4 track rows, then the model's friction rows (2 axles in
// the paper's model, 4 wheels in the car model; frictionRowCount), then the power limit's row
// when the car has one (powertrain.hpp). Arrays hold the most.
constexpr int kMaxStageInequalities = kTrackConstraints + kMaxFrictionRows + 1;  // 9
inline int powerRowIndex(const VehicleParams& p) {
  return kTrackConstraints + frictionRowCount(p);
}
inline int stageInequalityCount(const VehicleParams& p) {
  return powerRowIndex(p) + (p.hasPowerLimit() ? 1 : 0);
}

// Data of the reference path at node s_k.
struct StageData {
  double kappa = 0.0;
  double width_left = 0.0;
  double width_right = 0.0;
};

template <typename S>
struct StageOutputs {
  std::array<S, State::kSize> rate;  // f_s(x, u) = dx/ds at this point
  S time_rate;                       // dt/ds = 1 / s-dot
  S regularization;                  // u^T R u + q_beta (beta_dyn - beta_kin)^2
  // The accumulator's energy per metre of s, P_acc / s-dot [kWh/m] (powertrain.hpp, smoothed):
  // the integrand of the energy budget (LtoOptions::energy_per_lap_kwh).
  S energy_rate;
  // track (<= widths), friction (<= 1); the first stageInequalityCount(p) are the point's
  std::array<S, kMaxStageInequalities> inequalities;
};

// The objective's share of one point, with the grid's weights on time and regulariser
// (LtoGrid::time_weight, regularization_weight).
template <typename S>
S pointCost(const StageOutputs<S>& out, double time_weight, double regularization_weight) {
  return time_weight * out.time_rate + regularization_weight * out.regularization;
}

template <typename S>
ModelState<S> stageState(const std::array<S, kStageVars>& z) {
  return {z[0], z[1], z[2], z[3], z[4], z[5], z[6]};
}
template <typename S>
ModelInput<S> stageInput(const std::array<S, kStageVars>& z) {
  return {z[7], z[8]};
}

// The model at one collocation point; the scheme (lto_scheme.hpp) combines the points' rates
// and costs into defects and the objective.
template <typename S>
StageOutputs<S> evaluateStage(const VehicleParams& p, const std::array<S, kStageVars>& z,
                              const StageData& data) {
  const ModelState<S> x = stageState(z);
  const ModelInput<S> u = stageInput(z);
  StageOutputs<S> out;

  const ModelForces<S> forces = modelForces(p, x, u);
  const S sdot = progressRate(x, data.kappa);
  const S inv_sdot = 1.0 / sdot;
  // f_t inline (not via timeDerivative) so the forces are computed once per point.
  using std::cos;
  using std::sin;
  const S& sin_d = forces.sin_delta;
  const S& cos_d = forces.cos_delta;
  out.rate[0] = inv_sdot * (x.vx * sin(x.mu) + x.vy * cos(x.mu));
  out.rate[1] = inv_sdot * x.r - data.kappa;
  // The paper's model as the paper writes it; the car's v_x row carries the wheels' inertia.
  if (p.model == ModelKind::Car) {
    out.rate[2] = inv_sdot * ((forces.fx - forces.fy_front * sin_d + p.mass * x.vy * x.r) /
                              (p.mass + p.rotating_mass));
  } else {
    out.rate[2] = inv_sdot * ((forces.fx - forces.fy_front * sin_d) / p.mass + x.vy * x.r);
  }
  out.rate[3] = inv_sdot * ((forces.fy_rear + forces.fy_front * cos_d) / p.mass - x.vx * x.r);
  out.rate[4] =
      inv_sdot *
      ((forces.fy_front * p.lf * cos_d - forces.fy_rear * p.lr + forces.tv_moment) / p.yaw_inertia);
  out.rate[5] = inv_sdot * u.steer_rate;
  out.rate[6] = inv_sdot * u.throttle_rate;

  const LtoWeights& w = p.lto_weights;
  const S beta = sideslipMismatch(p, x);
  out.time_rate = inv_sdot;
  out.regularization = w.steering_rate * u.steer_rate * u.steer_rate +
                       w.throttle_rate * u.throttle_rate * u.throttle_rate +
                       w.slip_angle * beta * beta;

  const std::array<S, kTrackConstraints> track = trackConstraints(p, x);
  const std::array<S, kMaxFrictionRows> friction = frictionRows(p, forces);
  for (int i = 0; i < kTrackConstraints; ++i) out.inequalities[i] = track[i];
  for (int i = 0; i < kMaxFrictionRows; ++i) out.inequalities[kTrackConstraints + i] = friction[i];
  const S wheel_power = wheelDrivePower(forces, x);
  out.inequalities[kMaxStageInequalities - 1] = S(0.0);
  if (p.hasPowerLimit()) out.inequalities[powerRowIndex(p)] = powerLimitRow(p, wheel_power);
  out.energy_rate = accumulatorPower(p, wheel_power) * inv_sdot * (1.0 / kJoulesPerKwh);
  return out;
}

// Upper bounds of the stage inequalities (lower bounds are -inf): the track's widths, then 1 for
// the normalised friction and power rows.
inline std::array<double, kMaxStageInequalities> stageInequalityUpperBounds(const StageData& d) {
  return {d.width_left, d.width_left, d.width_right, d.width_right, 1.0, 1.0, 1.0, 1.0, 1.0};
}

// The box on a point's variables z_p. The track constraints bound n sharply; the boxes on n, mu,
// v_y and r only keep Ipopt's iterates sane. The others are the car's: speed (vx_max the LTO's
// limit, ltoSpeedLimit), steering and throttle and their rates.
struct StageBounds {
  std::array<double, kStageVars> lower;
  std::array<double, kStageVars> upper;
};
inline StageBounds stageVariableBounds(const VehicleParams& p, const StageData& d, double vx_max) {
  return {{-d.width_right, -1.2, p.vx_min, -0.5 * vx_max, -8.0, -p.steering_max, p.throttle_min,
           -p.steering_rate_max, -p.throttle_rate_max},
          {d.width_left, 1.2, vx_max, 0.5 * vx_max, 8.0, p.steering_max, p.throttle_max,
           p.steering_rate_max, p.throttle_rate_max}};
}

}  // namespace pitwall
