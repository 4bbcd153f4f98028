#pragma once

// The powertrain limit and the accumulator's power (docs/lto.md "Power and energy"), templated
// like the model so the LTO, MPC-Curv and the simulator's plants read the same equations.
//
// The drive power at the wheels is P_w = F_M v_x: the motor force at the contact patches times
// the wheel speed, which is v_x in a model without longitudinal slip. The accumulator delivers
// P_w / eta while the car drives (P_w > 0) and takes back eta_r |P_w| while it brakes, so
//   P_acc = P_w / eta            (P_w >= 0)
//   P_acc = eta_r P_w            (P_w <  0; eta_r = 0: friction brakes only)
// and the limit is P_acc <= P_max, i.e. F_M <= eta P_max / v_x.

#include <algorithm>
#include <cmath>

#include "solver/model/model_forces.hpp"
#include "solver/model/model_state.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

constexpr double kWattsPerKilowatt = 1e3;
constexpr double kJoulesPerKwh = 3.6e6;
// P_acc has a kink at P_w = 0. An NLP needs it smooth: |P_w| is taken as
// sqrt(P_w^2 + w^2) (w = VehicleParams::accumulator_kink_w), which overstates the accumulator
// power by at most (1/eta - eta_r) w / 2 (at P_w = 0) and by (1/eta - eta_r) w^2 / (4 |P_w|)
// elsewhere. With w = 300 W that is at most 176 W for the default car (on FSG at a budget of
// 80% of its free lap, the exact energy 0.3% below the budget), at a lap's mean ~14 kW.

// P_w = F_M v_x [W].
template <typename S>
S wheelDrivePower(const ModelForces<S>& f, const ModelState<S>& x) {
  return f.motor_force * x.vx;
}

// The power limit as a row normalised so the bound is 1: P_w / (eta P_max) <= 1. Only for a
// car with a power limit (VehicleParams::hasPowerLimit).
template <typename S>
S powerLimitRow(const VehicleParams& p, const S& wheel_power) {
  return wheel_power * (1.0 / (p.drivetrain_efficiency * p.max_power_kw * kWattsPerKilowatt));
}

// The largest motor force the limit leaves at speed v_x [N] (infinite without a limit or at rest:
// the limit binds a force only where the car moves).
inline double powerLimitedDriveForce(const VehicleParams& p, double vx) {
  if (!p.hasPowerLimit() || vx <= 0.0) return HUGE_VAL;
  return p.drivetrain_efficiency * p.max_power_kw * kWattsPerKilowatt / vx;
}

// F_M capped by the power limit at v_x (braking forces are not capped): what the inverter of a
// car with a power limit delivers.
inline double powerLimitedMotorForce(const VehicleParams& p, double motor_force, double vx) {
  return std::min(motor_force, powerLimitedDriveForce(p, vx));
}

// The driver command T whose motor force C_m T the limit lets through at v_x.
inline double powerLimitedThrottle(const VehicleParams& p, double throttle, double vx) {
  if (throttle <= 0.0 || p.motor_force <= 0.0) return throttle;
  return std::min(throttle, powerLimitedDriveForce(p, vx) / p.motor_force);
}

// P_acc with the kink smoothed over VehicleParams::accumulator_kink_w [W]: the integrand of the LTO's energy budget.
template <typename S>
S accumulatorPower(const VehicleParams& p, const S& wheel_power) {
  using std::sqrt;
  const double drive = 1.0 / p.drivetrain_efficiency;
  const double regen = p.regen_efficiency;
  const double w = p.accumulator_kink_w;
  return (0.5 * (drive + regen)) * wheel_power +
         (0.5 * (drive - regen)) * sqrt(wheel_power * wheel_power + w * w);
}

// P_acc itself, with the kink [W]: what the result reports.
inline double accumulatorPowerExact(const VehicleParams& p, double wheel_power) {
  return wheel_power >= 0.0 ? wheel_power / p.drivetrain_efficiency
                            : p.regen_efficiency * wheel_power;
}

}  // namespace pitwall
