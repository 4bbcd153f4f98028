#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall {

VehicleParams defaultVehicle() {
  VehicleParams v;
  v.name = "amz-gotthard";

  // fssim gotthard car.yaml. fssim replaces `l` by the URDF wheelbase (1.53 m) and splits it with
  // w_front = 0.5; b_F/b_R (1.22 m) are track widths despite their comments.
  v.mass = 190.0;
  v.yaw_inertia = 110.0;
  v.lf = 0.765;
  v.lr = 0.765;
  v.gravity = 9.81;

  // Ours: wheelbase 1.53 m plus nose and rear-wing overhangs of a typical FS car; the 1.22 m
  // track width plus one tyre width and a small margin.
  v.car_length = 2.9;
  v.car_width = 1.5;
  // Ours: the back-off from the edges that MPC-Curv was validated with on the simulator's `full`
  // plant (docs/mpc.md: with 5 cm, 2 of 7 FS tracks left by 0.101-0.102 m; with 10 cm all lap),
  // now the corridor of the LTO too.
  v.edge_margin = 0.10;

  // fssim's Magic Formula without E (the paper's simplified Pacejka). fssim applies D per wheel to
  // the wheel load, so it is a friction coefficient, which is how the model uses it per axle.
  v.tire_front = {12.56, -1.38, 1.60};
  v.tire_rear = {12.56, -1.38, 1.60};

  // fssim drivetrain: Fx = dc Cm1 - Cr0 - c_drag vx^2 with c_drag = 0.7 * 1.0 * 1.0.
  v.motor_force = 5000.0;
  v.rolling_resistance = 180.0;
  v.drag_coefficient = 0.7;
  // fssim's torque-vectoring K_p (its public getMTv() returns 0, the gain is still the one used).
  v.torque_vectoring_gain = 500.0;

  // FS rules cap the power drawn from the accumulator at 80 kW. Ours, the efficiency: motor times
  // inverter from the slopes of TUM's loss fits (racecar.ini machine_simple_b 1.046,
  // inverter_simple_b 1.140: 1/(1.046 * 1.140) = 0.84), rounded to 0.85 for an FS drivetrain.
  // No regeneration: braking is by the friction brakes (no source gives an FS regen figure).
  v.max_power_kw = 80.0;
  v.drivetrain_efficiency = 0.85;
  v.regen_efficiency = 0.0;

  // Ours: a friction circle (the motor force per axle uses the same mu F_N as the lateral force),
  // shrunk by 20% so the traction controller keeps a margin; lambda D g = 12.6 m/s^2 lateral,
  // close to the paper's GG plot.
  v.ellipse_long_weight = 1.0;
  v.ellipse_scale = 0.8;

  // Ours: FS-typical steering lock and actuator speeds; the paper's T in [-1, 1].
  v.steering_max = 0.45;
  v.steering_rate_max = 3.0;
  v.throttle_min = -1.0;
  v.throttle_max = 1.0;
  v.throttle_rate_max = 10.0;

  // Ours: the space-domain model divides by s-dot, so v_x stays away from 0; 30 m/s is a physical
  // cap (the paper used 17 m/s; LTO's --vmax lowers it per run).
  v.vx_min = 1.0;
  v.vx_max = 30.0;

  // Placeholders until the solver engineers tune them.
  v.lto_weights = {1e-3, 1e-4, 1e-2};
  v.mpc_weights = {0.1, 0.1, 1e-3, 1e-4, 1e-2};

  // The `full` plant (docs/sim.md). gotthard car.yaml: C_Down = 1.22*2.6*0.6, C_drag = 0.7*1*1,
  // h_cg = 0.262 m, E = -0.58, wheel inertia 0.4 kg m^2, r_dyn = 0.231 m, 4 wheels;
  // distances.yaml: wheels at y = +-0.6 m, a 1.2 m track width.
  PlantParams& plant = v.plant;
  plant.downforce_coefficient = 1.22 * 2.6 * 0.6;
  plant.drag_coefficient = 0.7;
  plant.aero_balance_front = 0.5;  // ours: the files give no centre of pressure; at the CoG
  plant.cog_height = 0.262;
  plant.track_width = 1.2;
  plant.tire_E = -0.58;
  // Ours (no source gives them): an FS steering motor as fast as the controller's rate box, 30 ms
  // lag and one control period of dead time; a 20 ms motor-force lag.
  plant.steering_rate_limit = 3.0;
  plant.steering_time_constant = 0.03;
  plant.steering_dead_time = 0.025;
  plant.motor_time_constant = 0.02;
  plant.wheel_inertia = 0.4;
  plant.wheel_radius = 0.231;
  plant.wheel_count = 4.0;
  // Ours: a 10 ms estimator delay and the noise of a GNSS/INS + visual odometry fusion.
  plant.estimation_latency = 0.01;
  plant.position_noise = 0.02;
  plant.heading_noise = 0.005;
  plant.speed_noise = 0.05;
  plant.yaw_rate_noise = 0.01;
  return v;
}

}  // namespace pitwall
