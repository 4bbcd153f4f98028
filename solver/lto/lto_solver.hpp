#pragma once

#include "solver/lto/lto_grid.hpp"
#include "solver/lto/lto_options.hpp"
#include "solver/lto/lto_result.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

class Track;

// Solves the paper's minimum-lap-time problem on the track's centre line. Never throws for a
// solver failure: the status says what happened. Throws std::invalid_argument for bad options.
// Ipopt 3.11's MUMPS is not thread-safe, so concurrent calls in one process are serialised.
LtoResult solveLto(const Track& track, const VehicleParams& vehicle, const LtoOptions& options,
                   const LtoProgressCallback& progress = {});

// The effective v_x upper bound: the option if given, else the vehicle's.
double ltoSpeedLimit(const VehicleParams& vehicle, const LtoOptions& options);

}  // namespace pitwall
