#pragma once

// The simulator's plant: the paper's model (solver/model/bicycle_model.hpp) in curvilinear
// coordinates of the track's centre line, with the progress s as a state so that kappa(s) can
// follow the car inside each RK4 stage (the MPC, by contrast, fixes kappa per stage).

#include "solver/model/model_state.hpp"
#include "solver/sim/car_state.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

struct PlantState {
  double s = 0.0;  // progress along the centre line, unwrapped (counts laps) [m]
  State x;         // [n, mu, v_x, v_y, r, delta, T]
};

// The command the actuators can follow: rates clamped to their boxes.
Input saturateInputRates(const VehicleParams& p, const Input& u);
// Steering angle and driver command clamped to their boxes (actuator end stops).
void clampActuators(const VehicleParams& p, State& x);

// d/dt of (s, x) with kappa(s) from the track, by the model with its low-speed branch
// (solver/model/low_speed_branch.hpp). A rate that pushes an actuator further into its end stop
// is zero, so the held input cannot wind the state past the box inside a step.
PlantState plantDerivative(const Track& track, const VehicleParams& p, const PlantState& state,
                           const Input& u);

// One classical RK4 step of length h, then the actuator clamp.
PlantState rk4PlantStep(const Track& track, const VehicleParams& p, const PlantState& state,
                        const Input& u, double h);

// `substeps` RK4 steps over dt with u held (rates saturated first).
PlantState stepPlant(const Track& track, const VehicleParams& p, const PlantState& state,
                     const Input& u, double dt, int substeps);

// What a perfect state estimator reports: (x, y) = r(s) + n normal, psi = heading(s) + mu.
CarState carStateFromPlant(const Track& track, const PlantState& state, double time);

// The plant state of a global pose: closest centre-line point (global search), mu wrapped to
// (-pi, pi].
PlantState plantFromCarState(const Track& track, const CarState& car);

// How far the car's farthest corner is beyond the track edge [m] (trackConstraints against the
// widths; negative = inside by that margin). `left` tells which edge is the worse one.
double trackViolation(const Track& track, const VehicleParams& p, const PlantState& state,
                      bool* left = nullptr);

bool isFinite(const PlantState& state);

}  // namespace pitwall
