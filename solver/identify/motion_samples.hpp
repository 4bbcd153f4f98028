#pragma once

#include <cstddef>
#include <vector>

#include "solver/sim/sim_result.hpp"

namespace pitwall {

// One instant of a logged run with the body's accelerations at it: what the vehicle model must
// reproduce from the state and the actuators' actual positions.
struct MotionSample {
  double time = 0.0;                      // [s]
  double vx = 0.0, vy = 0.0, r = 0.0;     // body velocities [m/s, m/s, rad/s]
  double delta = 0.0, T = 0.0;            // steering at the wheels [rad], motor [-]
  double dvx = 0.0, dvy = 0.0, dr = 0.0;  // their time derivatives
};

struct MotionSampleOptions {
  // Below this speed the slip angles, atan(v_y / v_x), say little of the tyre: rows are left out.
  double min_speed_mps = 3.0;
  // Rows whose spacing differs from the window's first by more than this share break the
  // window (a dropped message, a pause of the log).
  double spacing_tolerance = 0.05;
};

// The accelerations by the derivative of a least-squares quadratic through five rows centred on
// each row (Savitzky-Golay, -2 -1 0 1 2 over 10 dt): it differentiates a logged state estimate
// without amplifying its noise by 1/dt, and is exact for a quadratic in time. Rows without two
// evenly spaced neighbours on each side, or slower than min_speed_mps, give no sample.
std::vector<MotionSample> motionSamples(const std::vector<SimLogRow>& rows,
                                        const MotionSampleOptions& options = {});

}  // namespace pitwall
