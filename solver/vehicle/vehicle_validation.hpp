#pragma once

#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// Throws VehicleError naming the JSON key of the first parameter the solver cannot use: not
// finite, outside its documented range, given in implausible units, or inconsistent with
// another parameter (throttle_min >= throttle_max, vx_min >= vx_max, C == 0). Parameters built
// in code bypass the JSON reader, so the solvers call this too.
void validate(const VehicleParams& params);

}  // namespace pitwall
