#include "solver/sim/actuators.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pitwall {
namespace {

double lagFactor(double h, double time_constant) {
  return time_constant > 0.0 ? std::exp(-h / time_constant) : 0.0;
}

std::size_t substepsOf(double duration, double h) {
  return static_cast<std::size_t>(std::lround(std::max(0.0, duration) / h));
}

}  // namespace

Actuators::Actuators(const VehicleParams& p, double substep_s, ActuatorInput input)
    : p_(p),
      h_(substep_s),
      input_(input),
      steering_lag_factor_(lagFactor(substep_s, p.plant.steering_time_constant)),
      motor_lag_factor_(lagFactor(substep_s, p.plant.motor_time_constant)),
      delay_line_(substepsOf(p.plant.steering_dead_time, substep_s), 0.0) {
  if (!(substep_s > 0.0)) throw std::invalid_argument("Actuators: the substep must be positive");
}

void Actuators::reset(double delta, double T) {
  steering_command_ = delayed_steering_command_ = steering_ = delta;
  throttle_command_ = throttle_ = T;
  std::fill(delay_line_.begin(), delay_line_.end(), delta);
  delay_head_ = 0;
  rates_ = Input{};
}

void Actuators::command(const ActuatorCommand& c) {
  rates_ = c.rates;
  if (input_ == ActuatorInput::Targets) {
    steering_command_ = std::clamp(c.delta_target, -p_.steering_max, p_.steering_max);
    throttle_command_ = std::clamp(c.T_target, p_.throttle_min, p_.throttle_max);
  }
}

void Actuators::step() {
  const double lock = p_.steering_max;
  if (input_ == ActuatorInput::Rates) {
    steering_command_ = std::clamp(steering_command_ + h_ * rates_.steer_rate, -lock, lock);
    throttle_command_ =
        std::clamp(throttle_command_ + h_ * rates_.throttle_rate, p_.throttle_min, p_.throttle_max);
  }
  // The steering motor receives the command of one dead time ago.
  if (delay_line_.empty()) {
    delayed_steering_command_ = steering_command_;
  } else {
    delayed_steering_command_ = delay_line_[delay_head_];
    delay_line_[delay_head_] = steering_command_;
    delay_head_ = (delay_head_ + 1) % delay_line_.size();
  }
  const double target = delayed_steering_command_;
  const double lagged = target + (steering_ - target) * steering_lag_factor_;
  const double max_change = p_.plant.steering_rate_limit * h_;
  steering_ =
      std::clamp(steering_ + std::clamp(lagged - steering_, -max_change, max_change), -lock, lock);

  throttle_ = throttle_command_ + (throttle_ - throttle_command_) * motor_lag_factor_;
}

}  // namespace pitwall
