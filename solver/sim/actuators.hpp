#pragma once

// The `full` plant's actuators (docs/sim.md). With ActuatorInput::Rates the car's ECU integrates
// the controller's rates into a steering-angle and a motor command (what the controller reads
// back as T); with Targets the commands are the controller's set points, held over the period.
// The steering motor follows its command after a dead time, as a first-order lag limited in
// rate; the motor force follows its command as a first-order lag. Both lags are advanced
// exactly over each substep (command held), so a time constant of 0 means no lag.

#include <vector>

#include "solver/sim/actuator_input.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

class Actuators {
 public:
  // substep_s: the fixed step of step(); the dead time is rounded to whole substeps.
  Actuators(const VehicleParams& p, double substep_s, ActuatorInput input = ActuatorInput::Rates);

  // Commands and actual positions at these values, no command in flight.
  void reset(double delta, double T);

  // The controller's command for the coming period (rates already saturated).
  void command(const ActuatorCommand& command);
  // One substep.
  void step();

  double commandedSteering() const { return steering_command_; }
  double commandedThrottle() const { return throttle_command_; }
  double steering() const { return steering_; }  // at the wheels [rad]
  double throttle() const { return throttle_; }  // the motor's actual T [-]
  int deadTimeSubsteps() const { return static_cast<int>(delay_line_.size()); }

 private:
  const VehicleParams& p_;
  double h_;
  ActuatorInput input_;
  Input rates_;                     // of the current period (Rates)
  double steering_lag_factor_;      // exp(-h / tau_delta)
  double motor_lag_factor_;         // exp(-h / tau_motor)
  std::vector<double> delay_line_;  // steering commands in flight, ring buffer
  std::size_t delay_head_ = 0;
  double steering_command_ = 0.0;
  double delayed_steering_command_ = 0.0;  // the command as the steering motor receives it
  double steering_ = 0.0;
  double throttle_command_ = 0.0;
  double throttle_ = 0.0;
};

}  // namespace pitwall
