#include "solver/mpc/inputs_in_flight.hpp"

#include <algorithm>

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
    state.vx = std::max(state.vx, p.vx_min);
    s += std::max(step.progress, 0.0);
  }
  return state;
}

}  // namespace pitwall
