#pragma once

// The `full` plant's actuators (docs/sim.md). The controller commands rates; the car's ECU
// integrates them into a steering-angle and a motor command (what the controller reads back as
// delta and T). The steering motor follows the command after a dead time, as a first-order lag
// limited in rate; the motor force follows its command as a first-order lag. Both lags are
// advanced exactly over each substep (target held), so a time constant of 0 means no lag.

#include <vector>

#include "solver/model/model_state.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

class Actuators {
 public:
  // substep_s: the fixed step of step(); the dead time is rounded to whole substeps.
  Actuators(const VehicleParams& p, double substep_s);

  // Commands and actual positions at these values, no command in flight.
  void reset(double delta, double T);

  // One substep with these (already saturated) rates.
  void step(const Input& rates);

  double commandedSteering() const { return steering_command_; }
  double commandedThrottle() const { return throttle_command_; }
  double steering() const { return steering_; }  // at the wheels [rad]
  double throttle() const { return throttle_; }  // the motor's actual T [-]
  int deadTimeSubsteps() const { return static_cast<int>(delay_line_.size()); }

 private:
  const VehicleParams& p_;
  double h_;
  double steering_lag_factor_;      // exp(-h / tau_delta)
  double motor_lag_factor_;         // exp(-h / tau_motor)
  std::vector<double> delay_line_;  // steering rates in flight, ring buffer
  std::size_t delay_head_ = 0;
  double steering_command_ = 0.0;
  double delayed_steering_command_ = 0.0;  // the command as the steering motor receives it
  double steering_ = 0.0;
  double throttle_command_ = 0.0;
  double throttle_ = 0.0;
};

}  // namespace pitwall
