#pragma once

// The outside plant's car, read straight from a Pitwall vehicle JSON file with nlohmann-json.
// Deliberately no solver/ header: this plant is the judge of the controller, so it must not
// share the controller's reading of the file, its defaults or its model.

#include <string>

namespace outside {

struct Tyre {
  double B = 0.0;  // [1/rad]
  double C = 0.0;  // [-], negative with Pitwall's slip-angle sign
  double D = 0.0;  // peak friction coefficient [-]
};

struct CarParameters {
  double mass = 0.0;         // [kg]
  double yaw_inertia = 0.0;  // [kg m^2]
  double lf = 0.0;           // CoG to front axle [m]
  double lr = 0.0;           // CoG to rear axle [m]
  double length = 0.0;       // body outline for the edge check [m]
  double width = 0.0;        // [m]
  double gravity = 9.81;     // [m/s^2]
  Tyre front, rear;
  double tyre_E = 0.0;               // Magic Formula curvature [-]
  double motor_force = 0.0;          // drive force per unit of T [N]
  double rolling_resistance = 0.0;   // [N]
  double torque_vectoring_gain = 0;  // the car's own yaw-rate controller [N m s/rad]
  double steering_max = 0.0;         // [rad]
  double steering_rate_max = 0.0;    // rate limit of the steering motor [rad/s]
  double throttle_min = -1.0;
  double throttle_max = 1.0;
  double throttle_rate_max = 0.0;  // [1/s], only to clamp the rates wiring
  double downforce = 0.0;          // c_down [kg/m]
  double drag = 0.0;               // c_drag [kg/m]
  double aero_front = 0.5;         // share of the downforce on the front axle
  double cog_height = 0.0;         // [m]
  double track_width = 0.0;        // between left and right wheels [m]
  double wheel_inertia = 0.0;      // per wheel [kg m^2]
  double wheel_radius = 0.0;       // [m]
  double wheel_count = 4.0;

  double wheelbase() const { return lf + lr; }
  // The wheels' spin-up as an equivalent mass on the longitudinal motion [kg].
  double wheelMass() const {
    return wheel_radius > 0.0 ? wheel_count * wheel_inertia / (wheel_radius * wheel_radius) : 0.0;
  }
};

// Throws std::runtime_error naming the file and the key that is missing or not a number.
CarParameters readCarParameters(const std::string& path);

}  // namespace outside
