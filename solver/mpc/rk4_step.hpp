#pragma once

// One RK4 step of the time-domain model with the curvature fixed over the step: MPC-Curv fixes
// s (and so kappa) per stage from its previous solution (paper §III-B). Templated like the model
// so the MPC linearises exactly what it predicts. The model carries its low-speed branch
// (low_speed_branch.hpp), so a plan can start from a car at rest.

#include "solver/model/bicycle_model.hpp"
#include "solver/model/low_speed_branch.hpp"

namespace pitwall {

template <typename S>
ModelState<S> addScaled(const ModelState<S>& x, double h, const ModelState<S>& d) {
  return {x.n + h * d.n, x.mu + h * d.mu,       x.vx + h * d.vx, x.vy + h * d.vy,
          x.r + h * d.r, x.delta + h * d.delta, x.T + h * d.T};
}

template <typename S>
struct Rk4Result {
  ModelState<S> next;
  S progress;  // integral of s-dot over the step [m]
};

template <typename S>
Rk4Result<S> rk4Step(const VehicleParams& p, const ModelState<S>& x, const ModelInput<S>& u,
                     double kappa, double dt) {
  const LowSpeedBranch b = lowSpeedBranchOf(p);
  const ModelState<S> k1 = lowSpeedTimeDerivative(p, b, x, u, kappa);
  const ModelState<S> x2 = addScaled(x, 0.5 * dt, k1);
  const ModelState<S> k2 = lowSpeedTimeDerivative(p, b, x2, u, kappa);
  const ModelState<S> x3 = addScaled(x, 0.5 * dt, k2);
  const ModelState<S> k3 = lowSpeedTimeDerivative(p, b, x3, u, kappa);
  const ModelState<S> x4 = addScaled(x, dt, k3);
  const ModelState<S> k4 = lowSpeedTimeDerivative(p, b, x4, u, kappa);
  const S s1 = progressRate(x, kappa);
  const S s2 = progressRate(x2, kappa);
  const S s3 = progressRate(x3, kappa);
  const S s4 = progressRate(x4, kappa);
  Rk4Result<S> out;
  const double w = dt / 6.0;
  out.next = {x.n + w * (k1.n + 2.0 * k2.n + 2.0 * k3.n + k4.n),
              x.mu + w * (k1.mu + 2.0 * k2.mu + 2.0 * k3.mu + k4.mu),
              x.vx + w * (k1.vx + 2.0 * k2.vx + 2.0 * k3.vx + k4.vx),
              x.vy + w * (k1.vy + 2.0 * k2.vy + 2.0 * k3.vy + k4.vy),
              x.r + w * (k1.r + 2.0 * k2.r + 2.0 * k3.r + k4.r),
              x.delta + w * (k1.delta + 2.0 * k2.delta + 2.0 * k3.delta + k4.delta),
              x.T + w * (k1.T + 2.0 * k2.T + 2.0 * k3.T + k4.T)};
  out.progress = w * (s1 + 2.0 * s2 + 2.0 * s3 + s4);
  return out;
}

}  // namespace pitwall
