#include "solver/sim/plant.hpp"

#include <algorithm>
#include <cmath>

#include "solver/model/bicycle_model.hpp"
#include "solver/model/low_speed_branch.hpp"
#include "solver/model/powertrain.hpp"
#include "solver/track/periodic_coordinate.hpp"

namespace pitwall {
namespace {

PlantState addScaled(const PlantState& a, double h, const PlantState& d) {
  PlantState out;
  out.s = a.s + h * d.s;
  out.x = {a.x.n + h * d.x.n, a.x.mu + h * d.x.mu,       a.x.vx + h * d.x.vx, a.x.vy + h * d.x.vy,
           a.x.r + h * d.x.r, a.x.delta + h * d.x.delta, a.x.T + h * d.x.T};
  return out;
}

// Zero when the rate pushes `value` further past a bound it already touches.
double stopAtBound(double rate, double value, double lower, double upper) {
  if ((value >= upper && rate > 0.0) || (value <= lower && rate < 0.0)) return 0.0;
  return rate;
}

}  // namespace

Input saturateInputRates(const VehicleParams& p, const Input& u) {
  return {std::clamp(u.steer_rate, -p.steering_rate_max, p.steering_rate_max),
          std::clamp(u.throttle_rate, -p.throttle_rate_max, p.throttle_rate_max)};
}

void clampActuators(const VehicleParams& p, State& x) {
  x.delta = std::clamp(x.delta, -p.steering_max, p.steering_max);
  x.T = std::clamp(x.T, p.throttle_min, p.throttle_max);
}

PlantState plantDerivative(const Track& track, const VehicleParams& p, const PlantState& state,
                           const Input& u) {
  const double kappa = track.curvature(state.s);
  const Input effective{stopAtBound(u.steer_rate, state.x.delta, -p.steering_max, p.steering_max),
                        stopAtBound(u.throttle_rate, state.x.T, p.throttle_min, p.throttle_max)};
  PlantState d;
  d.s = progressRate(state.x, kappa);
  // The controller's own equations, low-speed branch included: the car can stand and start. The
  // motor gives what the power limit lets through of the command (powertrain.hpp); T itself,
  // the command, still follows its rate.
  State driven = state.x;
  driven.T = powerLimitedThrottle(p, state.x.T, state.x.vx);
  d.x = lowSpeedTimeDerivative(p, lowSpeedBranchOf(p), driven, effective, kappa);
  return d;
}

PlantState rk4PlantStep(const Track& track, const VehicleParams& p, const PlantState& state,
                        const Input& u, double h) {
  const PlantState k1 = plantDerivative(track, p, state, u);
  const PlantState k2 = plantDerivative(track, p, addScaled(state, 0.5 * h, k1), u);
  const PlantState k3 = plantDerivative(track, p, addScaled(state, 0.5 * h, k2), u);
  const PlantState k4 = plantDerivative(track, p, addScaled(state, h, k3), u);
  PlantState next = addScaled(state, h / 6.0, k1);
  next = addScaled(next, h / 3.0, k2);
  next = addScaled(next, h / 3.0, k3);
  next = addScaled(next, h / 6.0, k4);
  clampActuators(p, next.x);
  return next;
}

PlantState stepPlant(const Track& track, const VehicleParams& p, const PlantState& state,
                     const Input& u, double dt, int substeps) {
  const Input held = saturateInputRates(p, u);
  const int count = std::max(1, substeps);
  const double h = dt / count;
  PlantState next = state;
  for (int k = 0; k < count; ++k) next = rk4PlantStep(track, p, next, held, h);
  return next;
}

CarState carStateFromPlant(const Track& track, const PlantState& state, double time) {
  const Eigen::Vector2d position = track.toCartesian(state.s, state.x.n);
  CarState car;
  car.time = time;
  car.x = position.x();
  car.y = position.y();
  const double psi = track.heading(state.s) + state.x.mu;
  car.psi = wrapAngle(psi);
  car.vx = state.x.vx;
  car.vy = state.x.vy;
  car.r = state.x.r;
  car.delta = state.x.delta;
  car.T = state.x.T;
  return car;
}

PlantState plantFromCarState(const Track& track, const CarState& car) {
  const Track::Frenet f = track.project({car.x, car.y});
  const double mu = car.psi - track.heading(f.s);
  PlantState state;
  state.s = f.s;
  state.x = {f.n, wrapAngle(mu), car.vx, car.vy, car.r, car.delta, car.T};
  return state;
}

double trackViolation(const Track& track, const VehicleParams& p, const PlantState& state,
                      bool* left) {
  // The farthest corner: the maximum over the branches of trackConstraints, with |cos mu| so
  // that a spun car (|mu| > pi/2) still counts its full width.
  const double along = 0.5 * p.car_length * std::abs(std::sin(state.x.mu));
  const double across = 0.5 * p.car_width * std::abs(std::cos(state.x.mu));
  const double left_excess = state.x.n + along + across - track.widthLeft(state.s);
  const double right_excess = -state.x.n + along + across - track.widthRight(state.s);
  if (left) *left = left_excess >= right_excess;
  return std::max(left_excess, right_excess);
}

bool isFinite(const PlantState& state) {
  if (!std::isfinite(state.s)) return false;
  for (double v : state.x.toArray()) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace pitwall
