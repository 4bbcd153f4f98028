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

Actuators::Actuators(const VehicleParams& p, double substep_s)
    : p_(p),
      h_(substep_s),
      steering_lag_factor_(lagFactor(substep_s, p.plant.steering_time_constant)),
      motor_lag_factor_(lagFactor(substep_s, p.plant.motor_time_constant)),
      delay_line_(substepsOf(p.plant.steering_dead_time, substep_s), 0.0) {
  if (!(substep_s > 0.0)) throw std::invalid_argument("Actuators: the substep must be positive");
}

void Actuators::reset(double delta, double T) {
  steering_command_ = delayed_steering_command_ = steering_ = delta;
  throttle_command_ = throttle_ = T;
  std::fill(delay_line_.begin(), delay_line_.end(), 0.0);
  delay_head_ = 0;
}

void Actuators::step(const Input& rates) {
  const double lock = p_.steering_max;
  steering_command_ = std::clamp(steering_command_ + h_ * rates.steer_rate, -lock, lock);
  double delayed_rate = rates.steer_rate;
  if (!delay_line_.empty()) {
    delayed_rate = delay_line_[delay_head_];
    delay_line_[delay_head_] = rates.steer_rate;
    delay_head_ = (delay_head_ + 1) % delay_line_.size();
  }
  delayed_steering_command_ =
      std::clamp(delayed_steering_command_ + h_ * delayed_rate, -lock, lock);
  const double target = delayed_steering_command_;
  const double lagged = target + (steering_ - target) * steering_lag_factor_;
  const double max_change = p_.plant.steering_rate_limit * h_;
  steering_ =
      std::clamp(steering_ + std::clamp(lagged - steering_, -max_change, max_change), -lock, lock);

  throttle_command_ =
      std::clamp(throttle_command_ + h_ * rates.throttle_rate, p_.throttle_min, p_.throttle_max);
  throttle_ = throttle_command_ + (throttle_ - throttle_command_) * motor_lag_factor_;
}

}  // namespace pitwall
