#pragma once

// The car the LTO plans with, made from the vehicle file's car and the options, and the
// quantities of it the NLP's bounds use. One home, so the solve and its sensitivities
// (lap_time_sensitivity.hpp) perturb a file parameter and see the NLP the solve would build.

#include "solver/lto/lto_options.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// The file's car as the LTO plans it (options.model): the actuators' lags stay out (a lap's
// time scale does not resolve them), the wheels' inertia and rate limits come in (withModel).
VehicleParams ltoVehicle(const VehicleParams& file_vehicle, const LtoOptions& options);

// The effective v_x upper bound: the option if given, else the vehicle's.
double ltoSpeedLimit(const VehicleParams& vehicle, const LtoOptions& options);

// How far inside the track edges the LTO's bounds keep the car's outline [m]: the edge margin,
// and for a scheme with rows between its collocation points an allowance for them.
double ltoInset(const VehicleParams& vehicle, LtoScheme scheme);

}  // namespace pitwall
