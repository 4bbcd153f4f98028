#pragma once

// The rigid-body dynamics of the `full` plant (docs/sim.md): the paper's curvilinear bicycle
// kinematics with four wheels under them. Each wheel carries its own normal load (aero, load
// transfer: wheel_loads.hpp), a Magic Formula lateral force with E and a longitudinal force (a
// quarter of the motor force plus the torque-vectoring split), combined on the friction ellipse
// (combined_slip.hpp). The wheels' rotational inertia is an equivalent mass on v_x.
//
// The actuator states x.delta (steering angle at the wheels) and x.T (the motor's actual
// command) are held here; their dynamics live in actuators.hpp.

#include "solver/sim/plant.hpp"
#include "solver/sim/wheel_loads.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

struct FullPlantForces {
  WheelLoads loads;
  double alpha_front = 0.0, alpha_rear = 0.0;  // [rad]
  double fx_tires = 0.0;                       // sum of the wheels' longitudinal forces [N]
  double fy_front = 0.0, fy_rear = 0.0;        // axle lateral forces [N]
  double tv_moment = 0.0;                      // yaw moment of the left/right force split [N m]
  double resistance = 0.0;                     // rolling resistance + aero drag [N]
  double ax = 0.0, ay = 0.0;                   // body accelerations of the CoG [m/s^2]
};

// Forces at state x with the loads consistent with the accelerations they produce (a fixed
// point of loads -> forces -> accelerations, iterated from the static loads).
FullPlantForces fullPlantForces(const VehicleParams& p, const State& x);

// d/dt of (s, n, mu, v_x, v_y, r); the delta and T rows are 0.
PlantState fullPlantDerivative(const VehicleParams& p, const State& x, double kappa);

// One RK4 step of length h of the body with the actuators held, kappa(s) from the track.
PlantState rk4FullPlantStep(const Track& track, const VehicleParams& p, const PlantState& state,
                            double h);

}  // namespace pitwall
