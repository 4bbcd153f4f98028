#include "solver/vehicle/plant_fields.hpp"

#include <limits>

namespace pitwall {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr ParamRange closedRange(double lo, double hi, double units_above) {
  return {lo, false, hi, false, units_above};
}
constexpr ParamRange positiveUpTo(double hi, double units_above) {
  return {0.0, true, hi, false, units_above};
}

}  // namespace

std::vector<VehicleField> plantFields() {
  // Upper bounds well beyond any car; the "wrong units" thresholds catch milliseconds for
  // seconds, millimetres for metres, degrees for radians.
  return {
      {"plant.downforce_coefficient_kg_per_m",
       "kg/m",
       [](VehicleParams& v) -> double& { return v.plant.downforce_coefficient; },
       closedRange(0.0, 50.0, kInf),
       {"C_Down", "c_down"}},
      {"plant.drag_coefficient_kg_per_m",
       "kg/m",
       [](VehicleParams& v) -> double& { return v.plant.drag_coefficient; },
       closedRange(0.0, 50.0, kInf),
       {"C_drag", "c_drag"}},
      {"plant.aero_balance_front",
       "-",
       [](VehicleParams& v) -> double& { return v.plant.aero_balance_front; },
       closedRange(0.0, 1.0, kInf),
       {"aero_balance"}},
      {"plant.cog_height_m",
       "m",
       [](VehicleParams& v) -> double& { return v.plant.cog_height; },
       closedRange(0.0, 2.0, 10.0),
       {"h_cg", "cog_height"}},
      {"plant.track_width_m",
       "m",
       [](VehicleParams& v) -> double& { return v.plant.track_width; },
       positiveUpTo(5.0, 10.0),
       {"track_width", "b_F", "b_R"}},
      {"plant.tire_E",
       "-",
       [](VehicleParams& v) -> double& { return v.plant.tire_E; },
       // E <= 1 keeps the Magic Formula monotone in its argument.
       closedRange(-10.0, 1.0, kInf),
       {"E"}},
      {"plant.steering_rate_limit_rad_per_s",
       "rad/s",
       [](VehicleParams& v) -> double& { return v.plant.steering_rate_limit; },
       positiveUpTo(50.0, 1000.0),
       {"steering_rate_limit"}},
      {"plant.steering_time_constant_s",
       "s",
       [](VehicleParams& v) -> double& { return v.plant.steering_time_constant; },
       closedRange(0.0, 1.0, 10.0),
       {"steering_time_constant", "tau_delta"}},
      {"plant.steering_dead_time_s",
       "s",
       [](VehicleParams& v) -> double& { return v.plant.steering_dead_time; },
       closedRange(0.0, 0.5, 10.0),
       {"steering_dead_time"}},
      {"plant.motor_time_constant_s",
       "s",
       [](VehicleParams& v) -> double& { return v.plant.motor_time_constant; },
       closedRange(0.0, 1.0, 10.0),
       {"motor_time_constant", "tau_motor"}},
      {"plant.wheel_inertia_kgm2",
       "kg m^2",
       [](VehicleParams& v) -> double& { return v.plant.wheel_inertia; },
       closedRange(0.0, 10.0, kInf),
       {"inertia", "wheel_inertia"}},
      {"plant.wheel_radius_m",
       "m",
       [](VehicleParams& v) -> double& { return v.plant.wheel_radius; },
       positiveUpTo(1.5, 10.0),
       {"r_dyn", "wheel_radius"}},
      {"plant.wheel_count",
       "-",
       [](VehicleParams& v) -> double& { return v.plant.wheel_count; },
       closedRange(0.0, 8.0, kInf),
       {"nm_wheels"}},
      {"plant.estimation_latency_s",
       "s",
       [](VehicleParams& v) -> double& { return v.plant.estimation_latency; },
       closedRange(0.0, 0.5, 10.0),
       {"latency"}},
      {"plant.position_noise_m",
       "m",
       [](VehicleParams& v) -> double& { return v.plant.position_noise; },
       closedRange(0.0, 5.0, kInf),
       {}},
      {"plant.heading_noise_rad",
       "rad",
       [](VehicleParams& v) -> double& { return v.plant.heading_noise; },
       closedRange(0.0, 1.0, 10.0),
       {}},
      {"plant.speed_noise_mps",
       "m/s",
       [](VehicleParams& v) -> double& { return v.plant.speed_noise; },
       closedRange(0.0, 5.0, kInf),
       {}},
      {"plant.yaw_rate_noise_rad_per_s",
       "rad/s",
       [](VehicleParams& v) -> double& { return v.plant.yaw_rate_noise; },
       closedRange(0.0, 1.0, 10.0),
       {}},
  };
}

}  // namespace pitwall
