#include "solver/lto/lto_initial_guess.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include <Eigen/Dense>

#include "solver/model/jet.hpp"
#include "solver/model/magic_formula.hpp"

namespace pitwall {
namespace {

// Both slip angles below the tyre's peak, inputs within their boxes.
bool onStableBranch(const VehicleParams& p, double vx, const Eigen::Matrix<double, 5, 1>& y) {
  const State x{0.0, y[0], vx, y[1], y[2], y[3], y[4]};
  const ModelForces<double> f = modelForces(p, x);
  const double E = p.model == ModelKind::Car ? p.plant.tire_E : 0.0;
  auto peak = [E](const TireParams& t) { return magicFormulaPeakSlip(t, E); };
  return std::abs(f.alpha_front) < peak(p.tire_front) &&
         std::abs(f.alpha_rear) < peak(p.tire_rear) && std::abs(y[3]) <= p.steering_max &&
         y[4] >= p.throttle_min && y[4] <= p.throttle_max && std::abs(y[0]) < 0.5;
}

// Quasi-steady state on the centre line: given v_x, kappa and the longitudinal acceleration a
// along the speed profile, find [mu, v_y, r, delta, T] with n-dot = 0, mu-dot = 0,
// v_x-dot = a, v_y-dot = 0, r-dot = 0. A guess built from these makes most of the LTO's defects
// vanish at the start, which is what keeps Ipopt out of its restoration phase.
std::optional<Eigen::Matrix<double, 5, 1>> quasiSteadyState(const VehicleParams& p, double kappa,
                                                            double vx, double accel) {
  using J = Jet<5>;
  Eigen::Matrix<double, 5, 1> y;
  // Start from the kinematic bicycle: the rear axle follows the path, so the CoG side-slips by
  // atan(l_R kappa); starting at v_y = 0 would put the rear slip angle past the tyre peak on FS
  // hairpins (l_R kappa ~ 0.19 rad at R = 4 m).
  const double beta = std::atan(p.lr * kappa);
  y << -beta, vx * std::tan(beta), kappa * vx, std::atan(kappa * p.wheelbase()), 0.0;
  for (int it = 0; it < 100; ++it) {
    const ModelState<J> x{J(0.0),
                          J::variable(y[0], 0),
                          J(vx),
                          J::variable(y[1], 1),
                          J::variable(y[2], 2),
                          J::variable(y[3], 3),
                          J::variable(y[4], 4)};
    const ModelState<J> d = timeDerivative(p, x, ModelInput<J>{}, kappa);
    const std::array<J, 5> residual = {d.n, d.mu, d.vx - accel, d.vy, d.r};
    Eigen::Matrix<double, 5, 1> f;
    Eigen::Matrix<double, 5, 5> jac;
    for (int i = 0; i < 5; ++i) {
      f[i] = residual[i].v;
      jac.row(i) = residual[i].g.transpose();
    }
    if (f.norm() < 1e-9) return onStableBranch(p, vx, y) ? std::optional(y) : std::nullopt;
    Eigen::Matrix<double, 5, 1> step = jac.fullPivLu().solve(f);
    if (!step.allFinite()) return std::nullopt;
    // Damped: the tyre curve has a second, unstable branch past its peak, and full Newton steps
    // from the kinematic start can jump onto it.
    const double largest = step.head<4>().cwiseAbs().maxCoeff();
    if (largest > 0.05) step *= 0.05 / largest;
    y -= step;
  }
  return std::nullopt;
}

}  // namespace

std::vector<double> curvatureLimitedSpeed(const VehicleParams& p, const LtoGrid& grid,
                                          double vx_max, double grip_fraction) {
  const int count = grid.pointCount();
  const double mu_grip =
      grip_fraction * p.ellipse_scale * std::min(std::abs(p.tire_front.D), std::abs(p.tire_rear.D));
  const double a_max = mu_grip * p.gravity;
  std::vector<double> v(count);
  for (int k = 0; k < count; ++k) {
    const double kappa = std::abs(grid.stages[k].kappa);
    v[k] = kappa > 1e-9 ? std::min(vx_max, std::sqrt(a_max / kappa)) : vx_max;
    v[k] = std::max(v[k], p.vx_min);
  }
  const double a_drive = std::max(
      0.1, std::min(a_max, (p.motor_force * p.throttle_max - p.rolling_resistance) / p.mass));
  // Two sweeps each way make the periodic profile consistent across the start line.
  for (int sweep = 0; sweep < 2; ++sweep) {
    for (int k = 0; k < count; ++k) {
      const int next = (k + 1) % count;
      v[next] = std::min(v[next], std::sqrt(v[k] * v[k] + 2.0 * a_drive * grid.pointGap(k)));
    }
    for (int k = count - 1; k >= 0; --k) {
      const int prev = (k + count - 1) % count;
      v[prev] = std::min(v[prev], std::sqrt(v[k] * v[k] + 2.0 * a_max * grid.pointGap(prev)));
    }
  }
  return v;
}

std::vector<double> ltoInitialGuess(const VehicleParams& p, const LtoGrid& grid, double vx_max,
                                    double grip_fraction) {
  const int count = grid.pointCount();
  // 60% of the grip: fast enough to be near the optimum, far enough from the limit that the
  // quasi-steady states exist everywhere.
  const std::vector<double> v = curvatureLimitedSpeed(p, grid, vx_max, grip_fraction);
  std::vector<double> z(static_cast<size_t>(count) * kStageVars, 0.0);
  auto at = [&](int k, int i) -> double& { return z[static_cast<size_t>(k) * kStageVars + i]; };
  for (int k = 0; k < count; ++k) {
    const int next = (k + 1) % count;
    const double kappa = grid.stages[k].kappa;
    const double accel = (v[next] * v[next] - v[k] * v[k]) / (2.0 * grid.pointGap(k));
    at(k, 2) = v[k];
    if (const auto y = quasiSteadyState(p, kappa, v[k], accel)) {
      at(k, 1) = (*y)[0];
      at(k, 3) = (*y)[1];
      at(k, 4) = (*y)[2];
      at(k, 5) = (*y)[3];
      at(k, 6) = (*y)[4];
    } else {
      // Kinematic fallback where no quasi-steady state exists.
      const double beta = std::atan(p.lr * kappa);
      at(k, 1) = -beta;
      at(k, 3) = v[k] * std::tan(beta);
      at(k, 4) = kappa * v[k];
      at(k, 5) = std::atan(kappa * p.wheelbase());
      at(k, 6) = (p.mass * accel + p.rolling_resistance + p.drag_coefficient * v[k] * v[k]) /
                 p.motor_force;
    }
    at(k, 1) = std::clamp(at(k, 1), -0.5, 0.5);
    at(k, 5) = std::clamp(at(k, 5), -p.steering_max, p.steering_max);
    at(k, 6) = std::clamp(at(k, 6), p.throttle_min, p.throttle_max);
  }
  // Input rates that reproduce the next point's delta and T over one point spacing.
  for (int k = 0; k < count; ++k) {
    const int next = (k + 1) % count;
    const double dt = grid.pointGap(k) / v[k];
    at(k, 7) = std::clamp((at(next, 5) - at(k, 5)) / dt, -p.steering_rate_max, p.steering_rate_max);
    at(k, 8) = std::clamp((at(next, 6) - at(k, 6)) / dt, -p.throttle_rate_max, p.throttle_rate_max);
  }
  return z;
}

}  // namespace pitwall
