#pragma once

namespace pitwall {

// What the car's state estimator reports, and what every controller receives: the global pose
// and the body-frame velocities, plus the actuator states. Controllers convert it to the
// curvilinear coordinates of whatever reference path they follow.
struct CarState {
  double time = 0.0;  // [s]
  double x = 0.0;     // [m]
  double y = 0.0;     // [m]
  double psi = 0.0;   // heading, atan2 convention (0 = +x) [rad]
  double vx = 0.0;    // [m/s]
  double vy = 0.0;    // [m/s]
  double r = 0.0;     // yaw rate [rad/s]
  double delta = 0.0; // steering angle [rad]
  double T = 0.0;     // driver command [-]
};

}  // namespace pitwall
