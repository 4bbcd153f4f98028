#pragma once

#include <string>

#include "solver/vehicle/model_kind.hpp"
#include "solver/vehicle/plant_params.hpp"

namespace pitwall {

// Simplified Pacejka coefficients of one axle: F_y = F_N * D * sin(C * atan(B * alpha)).
// D is a friction coefficient (dimensionless), so the force scales with the axle's normal load.
struct TireParams {
  double B = 0.0;  // stiffness factor [1/rad]
  double C = 0.0;  // shape factor [-]; negative with the paper's slip-angle sign (see DESIGN.md)
  double D = 0.0;  // peak friction coefficient [-]
};

// Weights of the LTO cost regularisers (paper eq. for j_LTO). Dimensionless multipliers on
// squared SI quantities: R = diag(steering_rate, throttle_rate), q_beta on (beta_dyn - beta_kin)^2.
struct LtoWeights {
  double steering_rate = 0.0;  // on (d delta/dt)^2, (rad/s)^-2 s
  double throttle_rate = 0.0;  // on (dT/dt)^2, s^3
  double slip_angle = 0.0;     // q_beta on (beta_dyn - beta_kin)^2, s/rad^2
};

// Weights of the MPC-Curv cost (paper §III-B).
struct MpcWeights {
  double lateral_deviation = 0.0;  // q_n on n^2 [1/m^2]
  double heading_deviation = 0.0;  // q_mu on mu^2 [1/rad^2]
  double steering_rate = 0.0;
  double throttle_rate = 0.0;
  double slip_angle = 0.0;
};

// Every parameter of the paper's curvilinear dynamic bicycle model and its constraints, in SI
// units. The JSON keys (solver/vehicle/vehicle_json.cpp) carry the unit in their names.
struct VehicleParams {
  std::string name;

  // inertia and geometry
  double mass = 0.0;         // m [kg]
  double yaw_inertia = 0.0;  // I_z [kg m^2]
  double lf = 0.0;           // CoG to front axle [m]
  double lr = 0.0;           // CoG to rear axle [m]
  double car_length = 0.0;   // L_c, for the track constraints [m]
  double car_width = 0.0;    // W_c, for the track constraints [m]
  // How far inside the track edges the car's outline is planned [m], by the LTO and by MPC-Curv
  // alike: with car_length and car_width it draws the one corridor both levels keep
  // (docs/vehicle.md). A line planned to the edges is outside the corridor of a controller that
  // backs off from them, and the controller then rides its bound at every apex.
  double edge_margin = 0.0;
  double gravity = 9.81;  // g [m/s^2]
  // Equivalent mass of the rotating parts on v_x only, (m + m_rot) dv_x/dt = ... [kg]. 0 = the
  // paper's model (and the LTO's); not a vehicle-file key: MPC-Curv sets it from the plant
  // section's wheel inertia when MpcOptions::model_wheel_inertia is on.
  double rotating_mass = 0.0;

  // Which equations the model evaluates (model_kind.hpp): not a vehicle-file key, a choice of
  // the level that plans with the car (withModel below). ModelKind::Car reads the `plant`
  // section: it is the car the file describes.
  ModelKind model = ModelKind::Paper;
  // ModelKind::Car only: the actuators' first-order lags as the model sees them [s]. MPC-Curv
  // sets them (its 25 ms steps resolve a 20-30 ms lag); the LTO and the simulator's `model`
  // plant keep 0, the wheels at their command. The model takes the lag's response to the
  // commanded ramp, delta_wheel = delta - tau d(delta)/dt (bicycle_model.hpp).
  double model_steering_lag = 0.0;
  double model_motor_lag = 0.0;
  // ModelKind::Car only: where the model shares the tyres' friction. Not a
  // vehicle-file key: the LTO plans PerWheel, MPC-Curv PerAxle (MpcOptions::car_friction;
  // CarFriction in model_kind.hpp).
  CarFriction car_friction = CarFriction::PerWheel;

  TireParams tire_front;
  TireParams tire_rear;

  // drivetrain: F_x = C_m T - C_r0 - C_r2 v_x^2
  double motor_force = 0.0;            // C_m [N per unit of T]
  double rolling_resistance = 0.0;     // C_r0 [N]
  double drag_coefficient = 0.0;       // C_r2 [N s^2/m^2] = [kg/m]
  double torque_vectoring_gain = 0.0;  // p_tv [N m s/rad]

  // powertrain limit at the accumulator (solver/model/powertrain.hpp): the drive power at the
  // wheels F_M v_x is at most max_power_kw * drivetrain_efficiency; 0 = no power limit.
  double max_power_kw = 0.0;            // P_max, drawn from the accumulator [kW]
  double drivetrain_efficiency = 1.0;   // eta: wheel power / accumulator power when driving [-]
  double regen_efficiency = 0.0;        // eta_r: accumulator power / wheel power when braking [-]
  // Not a vehicle-file key: the width w [W] over which the LTO's energy budget smooths the kink
  // of the accumulator power at zero wheel power (powertrain.hpp). The LTO solves with a wide
  // kink first and narrows it to this one (lto_solver.cpp).
  double accumulator_kink_w = 300.0;
  bool hasPowerLimit() const { return max_power_kw > 0.0; }

  // friction ellipse per axle: (rho_long F_M/2)^2 + F_y^2 <= (lambda D F_N)^2
  double ellipse_long_weight = 1.0;  // rho_long [-]
  double ellipse_scale = 1.0;        // lambda [-]

  // box constraints a = [delta, T, d delta, dT]
  double steering_max = 0.0;       // |delta| <= [rad]
  double steering_rate_max = 0.0;  // |d delta/dt| <= [rad/s]
  double throttle_min = -1.0;      // T >= [-]
  double throttle_max = 1.0;       // T <= [-]
  double throttle_rate_max = 0.0;  // |dT/dt| <= [1/s]

  // speed bounds: the space-domain model divides by s-dot, so v_x stays positive
  double vx_min = 0.0;  // [m/s]
  double vx_max = 0.0;  // [m/s]

  LtoWeights lto_weights;
  MpcWeights mpc_weights;

  // The `full` simulator plant only (solver/sim/full_plant.hpp).
  PlantParams plant;

  double wheelbase() const { return lf + lr; }
  // The static axle loads (no aero, no load transfer): the paper's F_N.
  double normalLoadFront() const { return lr / (lf + lr) * mass * gravity; }
  double normalLoadRear() const { return lf / (lf + lr) * mass * gravity; }
};

// v planned with `model`: ModelKind::Car adds the wheels' inertia to the mass on v_x
// (plant.wheel_*) and takes the steering motor's slew limit as the bound on the steering rate
// when it is the tighter one; ModelKind::Paper leaves v as it is.
inline VehicleParams withModel(VehicleParams v, ModelKind model) {
  v.model = model;
  if (model == ModelKind::Car) {
    v.rotating_mass = v.plant.equivalentWheelMass();
    if (v.plant.steering_rate_limit > 0.0 && v.plant.steering_rate_limit < v.steering_rate_max) {
      v.steering_rate_max = v.plant.steering_rate_limit;
    }
  }
  return v;
}

// The drag coefficient c_d [kg/m] of `model`'s longitudinal equations: the vehicle file's plant
// drag for the car model (and the `full` plant, whose v_x it shares), the paper's otherwise.
inline double dragCoefficientOf(const VehicleParams& v, ModelKind model) {
  return model == ModelKind::Car ? v.plant.drag_coefficient : v.drag_coefficient;
}

}  // namespace pitwall
