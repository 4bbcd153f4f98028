#include "tests/car/outside_plant/actuators.hpp"

#include <algorithm>
#include <cmath>

namespace outside {

ActuatorInputs::ActuatorInputs(const CarParameters& car, Wiring wiring, double dead_time_s,
                               double h)
    : car_(car),
      wiring_(wiring),
      h_(h),
      steering_line_(static_cast<std::size_t>(std::lround(std::max(0.0, dead_time_s) / h)), 0.0),
      throttle_line_(steering_line_.size(), 0.0) {}

void ActuatorInputs::reset(double delta, double T) {
  steering_set_ = steering_delayed_ = delta;
  throttle_set_ = throttle_delayed_ = T;
  std::fill(steering_line_.begin(), steering_line_.end(), delta);
  std::fill(throttle_line_.begin(), throttle_line_.end(), T);
  head_ = 0;
  held_ = Command{delta, T, 0.0, 0.0};
}

void ActuatorInputs::command(const Command& c) {
  held_ = c;
  if (wiring_ == Wiring::Targets) {
    steering_set_ = std::clamp(c.delta_cmd, -car_.steering_max, car_.steering_max);
    throttle_set_ = std::clamp(c.T_cmd, car_.throttle_min, car_.throttle_max);
  }
}

void ActuatorInputs::step() {
  if (wiring_ == Wiring::Rates) {
    const double rate =
        std::clamp(held_.throttle_rate, -car_.throttle_rate_max, car_.throttle_rate_max);
    steering_set_ =
        std::clamp(steering_set_ + h_ * held_.steer_rate, -car_.steering_max, car_.steering_max);
    throttle_set_ = std::clamp(throttle_set_ + h_ * rate, car_.throttle_min, car_.throttle_max);
  }
  if (steering_line_.empty()) {
    steering_delayed_ = steering_set_;
    throttle_delayed_ = throttle_set_;
    return;
  }
  steering_delayed_ = steering_line_[head_];
  throttle_delayed_ = throttle_line_[head_];
  steering_line_[head_] = steering_set_;
  throttle_line_[head_] = throttle_set_;
  head_ = (head_ + 1) % steering_line_.size();
}

}  // namespace outside
