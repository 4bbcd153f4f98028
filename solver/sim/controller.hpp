#pragma once

#include "solver/model/model_state.hpp"
#include "solver/sim/car_state.hpp"

namespace pitwall {

// One control step's command and what it cost.
struct ControlOutput {
  Input u;                    // [d delta/dt, dT/dt], held for one control period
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
};

}  // namespace pitwall
