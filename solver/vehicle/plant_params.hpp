#pragma once

namespace pitwall {

// What the `full` simulator plant (solver/sim/full_plant.hpp) adds to the paper's model: the
// `plant` section of the vehicle JSON. They describe the car the controller drives, not the model
// it plans with; the one term MPC-Curv reads (with MpcOptions::model_wheel_inertia) is the wheels'
// inertia, from its own vehicle file, never the plant's. Defaults:
// solver/vehicle/default_vehicle.cpp (gotthard files where they give a value), docs/sim.md for each
// term's equation.
struct PlantParams {
  // aerodynamics: F_down = c_down v_x^2, F_drag = c_drag v_x^2
  double downforce_coefficient = 0.0;  // c_down [kg/m]
  double drag_coefficient = 0.0;       // c_drag [kg/m]
  double aero_balance_front = 0.5;     // share of the downforce on the front axle [-]

  // load transfer
  double cog_height = 0.0;   // h_cg [m]
  double track_width = 0.0;  // w, both axles [m]

  // Magic Formula curvature E of F_y = F_z D sin(C atan(B a - E (B a - atan(B a)))), both axles
  double tire_E = 0.0;  // [-]

  // actuators
  double steering_rate_limit = 0.0;     // |d delta/dt| of the steering motor [rad/s]
  double steering_time_constant = 0.0;  // first-order lag [s]
  double steering_dead_time = 0.0;      // [s]
  double motor_time_constant = 0.0;     // first-order lag of the motor force [s]

  // wheels: rotational inertia as an equivalent mass n I_w / r^2 on v_x
  double wheel_inertia = 0.0;  // I_w per wheel [kg m^2]
  double wheel_radius = 0.0;   // r_dyn [m]
  double wheel_count = 0.0;    // n [-]

  // state estimation: the controller sees the state this late, with this Gaussian noise
  double estimation_latency = 0.0;  // [s]
  double position_noise = 0.0;      // on x and y [m]
  double heading_noise = 0.0;       // on psi [rad]
  double speed_noise = 0.0;         // on v_x and v_y [m/s]
  double yaw_rate_noise = 0.0;      // on r [rad/s]

  double equivalentWheelMass() const {
    return wheel_radius > 0.0 ? wheel_count * wheel_inertia / (wheel_radius * wheel_radius) : 0.0;
  }
};

}  // namespace pitwall
