#pragma once

// Delay compensation for MPC-Curv: a car's steering acts a dead time after the command and its
// state estimate arrives late, so the controller plans from where the car will be when this
// step's command takes effect. The commands already sent but not yet acting are kept here (a
// fixed ring buffer, no allocation) and the measured state is rolled forward through them with
// the controller's own model.
//
// What is rolled forward: the steering rates (the measured delta is the angle at the wheels,
// which the rates in flight will still move). The throttle is held at the value the caller puts
// in x.T (MPC-Curv: its own command, which contains every rate sent). With a steering lag the
// angle follows the commanded one through it rather than moving by the rates directly: a ramp
// of the set point over each step when the car integrates rates, the step's end value held from
// its start when it takes targets.

#include <array>

#include "solver/model/model_state.hpp"
#include "solver/sim/actuator_input.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

class InputsInFlight {
 public:
  static constexpr int kMaxSteps = 16;

  // steps: the delay in control periods, clamped to [0, kMaxSteps].
  explicit InputsInFlight(int steps);

  void clear();                  // nothing in flight (after a reset)
  void push(const Input& sent);  // the command sent this step
  int steps() const { return steps_; }

  // x (at progress s on `path`) advanced through the inputs in flight, oldest first; s too.
  State predict(const VehicleParams& p, const Track& path, const State& x, double& s,
                double dt) const;
  // The same with a first-order steering lag of time constant steering_lag_s between the
  // commanded angle and the measured one (x.delta): over each step in flight the angle follows
  // the command (its ramp, or its held target) through the lag; commanded is the angle commanded
  // after every rate sent. The returned delta is the angle predicted at the wheels.
  State predict(const VehicleParams& p, const Track& path, const State& x, double& s, double dt,
                double steering_lag_s, double commanded, ActuatorInput actuator) const;

 private:
  int steps_;
  std::array<Input, kMaxSteps> sent_{};
  int head_ = 0;  // the oldest entry, overwritten by the next push
};

}  // namespace pitwall
