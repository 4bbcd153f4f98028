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
// v_x kappa and steering atan(l kappa), and the driver command that would give the car's bare
// mass the line's acceleration a_x there against rolling resistance and the drag of
// `longitudinal`'s equations (Car: the vehicle file's plant drag, as the `full` plant, the car
// model and a real car have; Paper: the paper's). A car whose v_x also spins up its wheels (the
// `full` plant, the car model: 30 kg on the default car) gets m / (m + m_w) of a_x, 86%: a start
// that brakes a little softer than the line (docs/mpc.md "The flying start's command"). Throws
// std::invalid_argument for an empty line or a non-finite a_x.
CarState flyingStart(const RaceLine& line, const VehicleParams& vehicle,
                     ModelKind longitudinal = ModelKind::Paper);
// The equations a simulation's v_x follows: the `full` plant's are the car model's.
ModelKind longitudinalModelOf(const SimOptions& options);

}  // namespace pitwall
