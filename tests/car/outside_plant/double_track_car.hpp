#pragma once

// The outside plant's car: a double-track (four-wheel) model in global coordinates, written
// without any of Pitwall's model code.
//   - each wheel's slip angle from its own velocity in the wheel frame (front wheels steered),
//     with the rolling speed floored at low speed so the car can stand and start at v = 0 (the
//     tyre then acts as a stiff damper on sideways sliding);
//   - each wheel's normal load: static share, aero downforce split by the balance, longitudinal
//     transfer m a_x h / L and lateral transfer m a_y h / w (shared by the axles as their static
//     loads), from the accelerations through a 20 ms first-order filter (the suspension), so
//     the loads are states and no algebraic loop arises;
//   - lateral force by the Magic Formula with E, F_z D g sin(C atan(B a - E (B a - atan B a))),
//     g the grip factor;
//   - longitudinal force per wheel: a quarter of C_m T plus the car's torque-vectoring split;
//     a negative T brakes (opposes the wheel's rolling, so a braked car stands still);
//   - a friction ellipse per wheel: where the demanded longitudinal and the lateral force ask
//     for more than D g F_z, both are scaled back onto the ellipse;
//   - the wheels' spin-up as an equivalent mass on v_x, rolling resistance and aero drag;
//   - the steering angle follows its (delayed) set point as a first-order lag limited to the
//     steering motor's rate, the motor's T its set point as a first-order lag.
// Integrated by classical RK4 at a fixed step with the set points held over the step.

#include <array>

#include "tests/car/outside_plant/car_parameters.hpp"

namespace outside {

struct CarState {
  double X = 0.0, Y = 0.0, psi = 0.0;  // CoG position [m], heading [rad]
  double vx = 0.0, vy = 0.0, r = 0.0;  // body-frame velocities [m/s], yaw rate [rad/s]
  double delta = 0.0;                  // steering angle at the wheels [rad]
  double T = 0.0;                      // the motor's actual T [-]
  double ax = 0.0, ay = 0.0;           // filtered accelerations for the load transfer [m/s^2]
};

struct Actuation {
  double steering_target = 0.0;  // the set point reaching the steering motor now
  double throttle_target = 0.0;  // the set point reaching the motor now
};

struct CarSettings {
  double grip = 1.0;                 // factor on both tyres' D
  double steering_lag_s = 0.05;      // first-order time constant of the steering
  double motor_lag_s = 0.02;         // first-order time constant of the motor
  double suspension_lag_s = 0.02;    // of the accelerations that move the loads
  double rolling_speed_floor = 0.5;  // [m/s] below this the slip angle's denominator stays
  double standstill_speed = 0.2;     // [m/s] brakes and rolling resistance fade in up to this
};

class DoubleTrackCar {
 public:
  DoubleTrackCar(const CarParameters& car, const CarSettings& settings);

  void step(CarState& x, const Actuation& a, double h) const;
  // The four corners of the body outline (length x width about the CoG).
  std::array<double, 8> corners(const CarState& x) const;

 private:
  CarState derivative(const CarState& x, const Actuation& a) const;

  const CarParameters& car_;
  CarSettings settings_;
};

}  // namespace outside
