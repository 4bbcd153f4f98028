#pragma once

// The outside plant's actuators, in the two ways a team wires a controller to a car:
//   Targets: the steering motor is position-controlled and takes delta_cmd as its set point, the
//            motor controller takes T_cmd; both hold the last value between commands.
//   Rates:   the car's ECU integrates steer_rate and throttle_rate every millisecond into its own
//            set points (clamped to the lock and the throttle range).
// Either way the set points reach the actuators one dead time late (a delay line of whole
// milliseconds). The steering follows its set point as a first-order lag limited in rate, the
// motor as a first-order lag. The lags are states of the car's ODE (double_track_car.hpp); this
// class owns the set points and the delay lines.

#include <vector>

#include "tests/car/outside_plant/car_parameters.hpp"

namespace outside {

enum class Wiring { Targets, Rates };

struct Command {
  double delta_cmd = 0.0;
  double T_cmd = 0.0;
  double steer_rate = 0.0;
  double throttle_rate = 0.0;
};

class ActuatorInputs {
 public:
  // h: the integration step [s]; dead_time_s is rounded to whole steps.
  ActuatorInputs(const CarParameters& car, Wiring wiring, double dead_time_s, double h);

  // Set points and everything in flight at these values.
  void reset(double delta, double T);
  // A new command from the controller (held until the next).
  void command(const Command& c);
  // Advances one step h; then steeringTarget()/throttleTarget() are what the actuators follow.
  void step();

  double steeringTarget() const { return steering_delayed_; }
  double throttleTarget() const { return throttle_delayed_; }
  // What the car reports back as T: the set point its motor controller works on now.
  double throttleSetPoint() const { return throttle_set_; }

 private:
  const CarParameters& car_;
  Wiring wiring_;
  double h_;
  Command held_;
  double steering_set_ = 0.0;
  double throttle_set_ = 0.0;
  std::vector<double> steering_line_;
  std::vector<double> throttle_line_;
  std::size_t head_ = 0;
  double steering_delayed_ = 0.0;
  double throttle_delayed_ = 0.0;
};

}  // namespace outside
