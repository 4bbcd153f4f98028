#pragma once

#include "solver/raceline/race_line.hpp"
#include "solver/sim/controller.hpp"
#include "solver/sim/sim_options.hpp"
#include "solver/sim/sim_result.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// Closed loop: every control period the controller gets the (noisy, on the full plant also late)
// CarState, its command is held over the period while the plant (options.plant: the model of
// solver/sim/plant.hpp or the full car of solver/sim/sim_plant.hpp; parameters `plant`, which may
// differ from the controller's own to model mismatch) is integrated in RK4 substeps. Laps,
// track limits and failures are checked after every substep. The log is reserved up front.
// Throws std::invalid_argument for bad options (non-positive period, Flying without a state).
SimResult runSimulation(const Track& track, const VehicleParams& plant, Controller& controller,
                        const SimOptions& options, const SimProgressCallback& progress = {});

// A flying start on the race line's first point: its pose and speed, the kinematic yaw rate
// v_x kappa and steering atan(l kappa), and the driver command that gives the line's
// acceleration a_x there against drag and rolling resistance (0 when the line has none).
CarState flyingStart(const RaceLine& line, const VehicleParams& vehicle);

}  // namespace pitwall
