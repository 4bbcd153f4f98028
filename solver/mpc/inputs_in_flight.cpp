#include "solver/mpc/inputs_in_flight.hpp"

#include <algorithm>
#include <cmath>

#include "solver/mpc/rk4_step.hpp"

namespace pitwall {

InputsInFlight::InputsInFlight(int steps) : steps_(std::clamp(steps, 0, kMaxSteps)) {}

void InputsInFlight::clear() {
  sent_.fill(Input{});
  head_ = 0;
}

void InputsInFlight::push(const Input& sent) {
  if (steps_ == 0) return;
  sent_[static_cast<std::size_t>(head_)] = sent;
  head_ = (head_ + 1) % steps_;
}

State InputsInFlight::predict(const VehicleParams& p, const Track& path, const State& x, double& s,
                              double dt) const {
  State state = x;
  for (int i = 0; i < steps_; ++i) {
    const Input& u = sent_[static_cast<std::size_t>((head_ + i) % steps_)];
    const auto step = rk4Step(p, state, Input{u.steer_rate, 0.0}, path.curvature(s), dt);
    state = step.next;
    state.delta = std::clamp(state.delta, -p.steering_max, p.steering_max);
    state.vx = std::max(state.vx, 0.0);
    s += std::max(step.progress, 0.0);
  }
  return state;
}

State InputsInFlight::predict(const VehicleParams& p, const Track& path, const State& x, double& s,
                              double dt, double steering_lag_s, double commanded,
                              ActuatorInput actuator) const {
  if (!(steering_lag_s > 0.0)) return predict(p, path, x, s, dt);
  // The command at the start of the oldest step in flight: the newest rates taken back off.
  double command = commanded;
  for (int i = 0; i < steps_; ++i) {
    command -= dt * sent_[static_cast<std::size_t>((head_ + i) % steps_)].steer_rate;
  }
  const double decay = std::exp(-dt / steering_lag_s);
  State state = x;
  for (int i = 0; i < steps_; ++i) {
    const Input& u = sent_[static_cast<std::size_t>((head_ + i) % steps_)];
    // A first-order lag driven by the ramp c(t) = command + rate t lags it by rate * tau once
    // settled: delta(dt) = c(dt) - rate tau + (delta(0) - command + rate tau) exp(-dt / tau).
    // Driven by the held target c(dt): delta(dt) = c(dt) + (delta(0) - c(dt)) exp(-dt / tau).
    const double next_command = command + dt * u.steer_rate;
    const double lead = actuator == ActuatorInput::Rates ? u.steer_rate * steering_lag_s : 0.0;
    const double from = actuator == ActuatorInput::Rates ? command : next_command;
    const double delta_end = next_command - lead + (state.delta - from + lead) * decay;
    const double rate =
        std::clamp((delta_end - state.delta) / dt, -p.steering_rate_max, p.steering_rate_max);
    const auto step = rk4Step(p, state, Input{rate, 0.0}, path.curvature(s), dt);
    state = step.next;
    state.delta = std::clamp(state.delta, -p.steering_max, p.steering_max);
    state.vx = std::max(state.vx, 0.0);
    s += std::max(step.progress, 0.0);
    command = next_command;
  }
  return state;
}

}  // namespace pitwall
