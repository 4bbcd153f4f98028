#pragma once

// The states a car may send first, for which mpc-curv builds a plan at start-up
// (MpcCurv::prepare), so that the first reply is a warm step wherever the car stands or rolls
// near the race line's start.
#include <vector>

#include "solver/raceline/race_line.hpp"
#include "solver/sim/car_state.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall::car {

// At rest on the race line's start; at rest on the track's centre line across from it (a grid
// box, and where `pitwall sim --start rest` starts); rolling at the line's speed on its start
// (a flying start, flyingStart()).
std::vector<CarState> expectedFirstStates(const RaceLine& line, const Track& track,
                                          const VehicleParams& vehicle);

}  // namespace pitwall::car
