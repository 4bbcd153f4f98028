#pragma once

#include "solver/model/model_state.hpp"
#include "solver/sim/car_state.hpp"

namespace pitwall {

// One control step's command and what it cost.
struct ControlOutput {
  Input u;                    // [d delta/dt, dT/dt], held for one control period
  // The controller's own command at the end of the period, for actuators that take set points
  // (a position-controlled steering motor, a torque-controlled motor): the steering angle and
  // driver command that its rates integrate to from its previous targets. A controller that
  // gives them sets has_targets; one that does not can only drive rate-integrating actuators.
  bool has_targets = false;
  double delta_target = 0.0;  // [rad]
  double T_target = 0.0;      // [-]
  bool ok = true;             // false: the controller fell back to its safe command
  double solve_time_s = 0.0;
  int iterations = 0;         // QP iterations
  double max_slack = 0.0;     // largest soft-constraint slack used
  double s_reference = 0.0;   // progress on the controller's reference path [m]
};

// A feedback controller at a fixed period (MPC-Curv, or a test controller).
class Controller {
 public:
  virtual ~Controller() = default;
  virtual ControlOutput control(const CarState& state) = 0;
  // Forget warm starts (new run, or the state jumped).
  virtual void reset() {}
  // At start-up, before the first control(): the state the car is expected to report first
  // (e.g. standing on the grid), so that the controller can do its cold-start work now rather
  // than in its first reply.
  virtual void prepare(const CarState& /*expected*/) {}
};

}  // namespace pitwall
