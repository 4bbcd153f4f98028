#pragma once

#include <vector>

#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// The car's friction envelope at one speed: the body-frame accelerations (a_x, a_y) its tyres
// can give within the model's friction constraints, the outline a g-g diagram draws around the
// points a lap used. Found from the model's own equations (modelForces, frictionEllipse and
// bodyAccelerations of solver/model), not from a formula of its own, so it follows the model:
// for every driver command T in the vehicle's range the largest slip of each axle whose
// friction rows stay <= 1 (and below the tyre's peak), at zero steering, from which
// bodyAccelerations gives the point. Speed enters where the model makes it (drag, and aero
// downforce in a model that has it).
struct FrictionEnvelope {
  double vx_mps = 0.0;
  // A closed outline, counter-clockwise from the strongest braking: the a_y >= 0 half by
  // rising T, then its mirror image (the car is symmetric).
  std::vector<double> ax_mps2;
  std::vector<double> ay_mps2;
  double max_ay_mps2 = 0.0;  // the largest lateral acceleration
  double min_ax_mps2 = 0.0;  // the strongest braking (a_y = 0)
  double max_ax_mps2 = 0.0;  // the strongest acceleration
};

// `samples` commands T between the strongest braking and the strongest drive the friction
// rows and the vehicle's throttle range allow (at least 3). Throws std::invalid_argument for a
// speed that is not positive.
FrictionEnvelope frictionEnvelope(const VehicleParams& vehicle, double vx_mps, int samples = 41);

// The speeds at which a g-g diagram of a lap from v_min to v_max draws the envelope: multiples
// of 5 m/s within the range (its ends rounded to the nearest), at most six.
std::vector<double> envelopeSpeeds(double v_min_mps, double v_max_mps);

}  // namespace pitwall
