#pragma once

// Tracks, a steady-state solver and small controllers for the simulator tests.
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "../track/synthetic_tracks.hpp"
#include "solver/model/bicycle_model.hpp"
#include "solver/sim/controller.hpp"
#include "solver/sim/plant.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall::test {

// Counter-clockwise circle of radius 30 m, 3 m to each edge, starting at (30, 0) heading north.
inline const Track& circleTrack() {
  static const Track track = Track::fromCenterline(circle(30.0, 200, 3.0, 3.0));
  return track;
}

// The steady cornering state at speed v on the centre line (n = 0) where every derivative of
// the model but s vanishes with zero input: Newton on [mu, v_y, r, delta, T].
inline PlantState steadyCornering(const Track& track, const VehicleParams& p, double v) {
  const double kappa = track.curvature(0.0);
  State x;
  x.vx = v;
  x.r = v * kappa;
  x.delta = std::atan(p.wheelbase() * kappa);
  x.T = (p.rolling_resistance + p.drag_coefficient * v * v) / p.motor_force;
  const auto residual = [&](const State& state) {
    const State d = timeDerivative(p, state, Input{}, kappa);
    return Eigen::Matrix<double, 5, 1>(d.n, d.mu, d.vx, d.vy, d.r);
  };
  const auto unknowns = [](State& state) {
    return std::array<double*, 5>{&state.mu, &state.vy, &state.r, &state.delta, &state.T};
  };
  for (int iteration = 0; iteration < 30; ++iteration) {
    const Eigen::Matrix<double, 5, 1> f = residual(x);
    if (f.norm() < 1e-13) break;
    Eigen::Matrix<double, 5, 5> jacobian;
    for (int j = 0; j < 5; ++j) {
      State shifted = x;
      const double h = 1e-7;
      *unknowns(shifted)[static_cast<std::size_t>(j)] += h;
      jacobian.col(j) = (residual(shifted) - f) / h;
    }
    const Eigen::Matrix<double, 5, 1> step = jacobian.partialPivLu().solve(-f);
    const auto z = unknowns(x);
    for (std::size_t j = 0; j < 5; ++j) *z[j] += step[static_cast<long>(j)];
  }
  return {0.0, x};
}

// Holds one input; `fail_first` steps report ok = false.
class ConstantInputController : public Controller {
 public:
  explicit ConstantInputController(Input u, int fail_first = 0) : u_(u), fail_first_(fail_first) {}
  ControlOutput control(const CarState& state) override {
    seen.push_back(state);
    ControlOutput out;
    out.u = u_;
    out.ok = calls_++ >= fail_first_;
    out.iterations = 3;
    return out;
  }
  void reset() override { calls_ = 0; }
  std::vector<CarState> seen;

 private:
  Input u_;
  int fail_first_;
  int calls_ = 0;
};

// Sends fixed actuator targets (and rates that disagree with them, which a targets actuator must
// ignore).
class TargetsController : public Controller {
 public:
  TargetsController(double delta_target, double T_target)
      : delta_target_(delta_target), T_target_(T_target) {}
  ControlOutput control(const CarState& state) override {
    seen.push_back(state);
    ControlOutput out;
    out.u = Input{-1.0, -5.0};
    out.has_targets = true;
    out.delta_target = delta_target_;
    out.T_target = T_target_;
    return out;
  }
  std::vector<CarState> seen;

 private:
  double delta_target_, T_target_;
};

// Pure pursuit on the centre line (kinematic bicycle to a look-ahead point) for the steering,
// PI on v_x for the driver command; rates follow the targets with a first-order gain.
class PurePursuitController : public Controller {
 public:
  PurePursuitController(const Track& track, const VehicleParams& p, double speed,
                        double lookahead = 6.0, double period = 0.025)
      : track_(track), p_(p), speed_(speed), lookahead_(lookahead), period_(period) {}

  ControlOutput control(const CarState& c) override {
    seen.push_back(c);
    const Eigen::Vector2d position(c.x, c.y);
    const Track::Frenet f =
        tracking_ ? track_.project(position, s_, 10.0) : track_.project(position);
    s_ = f.s;
    tracking_ = true;
    const Eigen::Vector2d target = track_.position(f.s + lookahead_);
    const Eigen::Vector2d to_target = target - position;
    const double alpha = std::remainder(std::atan2(to_target.y(), to_target.x()) - c.psi, 2 * M_PI);
    const double delta_target =
        std::atan(2.0 * p_.wheelbase() * std::sin(alpha) / to_target.norm());
    const double error = speed_ - c.vx;
    integral_ = std::clamp(integral_ + error * period_, -5.0, 5.0);
    const double feed_forward =
        (p_.rolling_resistance + p_.drag_coefficient * speed_ * speed_) / p_.motor_force;
    const double t_target = std::clamp(feed_forward + 0.3 * error + 0.1 * integral_, -1.0, 1.0);
    ControlOutput out;
    out.u.steer_rate = 10.0 * (delta_target - c.delta);
    out.u.throttle_rate = 10.0 * (t_target - c.T);
    out.s_reference = s_;
    return out;
  }
  void reset() override {
    tracking_ = false;
    integral_ = 0.0;
  }
  std::vector<CarState> seen;

 private:
  const Track& track_;
  VehicleParams p_;
  double speed_, lookahead_, period_;
  double s_ = 0.0, integral_ = 0.0;
  bool tracking_ = false;
};

}  // namespace pitwall::test
