#pragma once

// Normal loads of the four wheels of the `full` plant: static weight split by the CoG position,
// aerodynamic downforce split by the aero balance, longitudinal load transfer m a_x h / L and
// lateral load transfer (each side gains or loses m a_y h / w, the roll-moment balance) shared
// by the axles in proportion to their static load
// (equal roll stiffness distribution). A wheel whose load would go negative has lifted: 0.

#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

struct WheelLoads {
  double front_left = 0.0, front_right = 0.0, rear_left = 0.0, rear_right = 0.0;  // [N]

  double front() const { return front_left + front_right; }
  double rear() const { return rear_left + rear_right; }
  double total() const { return front() + rear(); }
};

// a_x, a_y: body-frame accelerations of the CoG [m/s^2] (a_y > 0 in a left turn, which loads the
// right wheels).
WheelLoads wheelLoads(const VehicleParams& p, double vx, double ax, double ay);

}  // namespace pitwall
