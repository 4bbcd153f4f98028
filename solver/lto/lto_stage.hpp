#pragma once

// One stage k of the LTO NLP (paper eq. LTO), over the stage variables z_k = [x_k (7), u_k (2)].
// Templated so the same code yields values (double), Jacobians (Jet) and Hessians (HessianJet).

#include <array>

#include "solver/model/bicycle_model.hpp"
#include "solver/model/constraints.hpp"

namespace pitwall {

constexpr int kStageVars = State::kSize + Input::kSize;                       // 9
constexpr int kStageInequalities = kTrackConstraints + kFrictionConstraints;  // 6

// Data of the reference path at node s_k.
struct StageData {
  double kappa = 0.0;
  double width_left = 0.0;
  double width_right = 0.0;
};

template <typename S>
struct StageOutputs {
  std::array<S, State::kSize> step;  // Delta s * f_s(x_k, u_k); defect is x_{k+1} - x_k - step
  S cost;                            // Delta s / s-dot + u^T R u + q_beta (beta_dyn - beta_kin)^2
  std::array<S, kStageInequalities> inequalities;  // track (<= widths), friction (<= 1)
};

template <typename S>
ModelState<S> stageState(const std::array<S, kStageVars>& z) {
  return {z[0], z[1], z[2], z[3], z[4], z[5], z[6]};
}
template <typename S>
ModelInput<S> stageInput(const std::array<S, kStageVars>& z) {
  return {z[7], z[8]};
}

template <typename S>
StageOutputs<S> evaluateStage(const VehicleParams& p, const std::array<S, kStageVars>& z,
                              const StageData& data, double ds) {
  const ModelState<S> x = stageState(z);
  const ModelInput<S> u = stageInput(z);
  StageOutputs<S> out;

  const ModelForces<S> forces = modelForces(p, x);
  const S sdot = progressRate(x, data.kappa);
  const S inv_sdot = 1.0 / sdot;
  // f_t inline (not via timeDerivative) so the forces are computed once per stage.
  using std::cos;
  using std::sin;
  const S sin_d = sin(x.delta);
  const S cos_d = cos(x.delta);
  const S ds_over_sdot = ds * inv_sdot;
  out.step[0] = ds_over_sdot * (x.vx * sin(x.mu) + x.vy * cos(x.mu));
  out.step[1] = ds_over_sdot * x.r - ds * data.kappa;
  out.step[2] = ds_over_sdot * ((forces.fx - forces.fy_front * sin_d) / p.mass + x.vy * x.r);
  out.step[3] = ds_over_sdot * ((forces.fy_rear + forces.fy_front * cos_d) / p.mass - x.vx * x.r);
  out.step[4] =
      ds_over_sdot *
      ((forces.fy_front * p.lf * cos_d - forces.fy_rear * p.lr + forces.tv_moment) / p.yaw_inertia);
  out.step[5] = ds_over_sdot * u.steer_rate;
  out.step[6] = ds_over_sdot * u.throttle_rate;

  const LtoWeights& w = p.lto_weights;
  const S beta = sideslipMismatch(p, x);
  out.cost = ds_over_sdot + w.steering_rate * u.steer_rate * u.steer_rate +
             w.throttle_rate * u.throttle_rate * u.throttle_rate + w.slip_angle * beta * beta;

  const std::array<S, kTrackConstraints> track = trackConstraints(p, x);
  const std::array<S, kFrictionConstraints> friction = frictionEllipse(p, forces);
  for (int i = 0; i < kTrackConstraints; ++i) out.inequalities[i] = track[i];
  for (int i = 0; i < kFrictionConstraints; ++i)
    out.inequalities[kTrackConstraints + i] = friction[i];
  return out;
}

// Upper bounds of the stage inequalities (lower bounds are -inf).
inline std::array<double, kStageInequalities> stageInequalityUpperBounds(const StageData& d) {
  return {d.width_left, d.width_left, d.width_right, d.width_right, 1.0, 1.0};
}

}  // namespace pitwall
