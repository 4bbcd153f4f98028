#pragma once

// The plant the simulator integrates, behind one interface: the paper's model (`model`) or the
// higher-fidelity car (`full`, full_plant_dynamics.hpp + actuators.hpp).

#include <memory>

#include "solver/sim/actuator_input.hpp"
#include "solver/sim/car_state.hpp"
#include "solver/sim/plant.hpp"
#include "solver/sim/plant_kind.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

class SimPlant {
 public:
  virtual ~SimPlant() = default;
  // The command of the coming control period (rates saturated, targets in their boxes), taken
  // as the plant's ActuatorInput says.
  virtual void command(const ActuatorCommand& command) = 0;
  // One substep of the fixed length given at construction, the command held.
  virtual void substep() = 0;
  // The body; x.delta and x.T are the actual steering angle and motor command.
  virtual const PlantState& state() const = 0;
  // What the car's sensors and ECU report, before estimation noise and latency: the body's pose
  // and velocities, the steering angle at the wheels (an encoder) and T as the ECU commands it
  // (no torque sensor).
  virtual CarState sensed(double time) const = 0;
};

// How the plant is driven: which plant, how its actuators take the command, its substep and the
// control period [s].
struct SimPlantSetup {
  PlantKind kind = PlantKind::Model;
  // The equations of the `model` plant (the controller's own: car or paper); the `full` plant has
  // its own.
  ModelKind model = ModelKind::Paper;
  ActuatorInput actuator = ActuatorInput::Rates;
  double substep_s = 0.0025;
  double period_s = 0.025;
};

// start: the initial body state (delta, T also the initial commands).
std::unique_ptr<SimPlant> makeSimPlant(const SimPlantSetup& setup, const Track& track,
                                       const VehicleParams& p, const PlantState& start);

}  // namespace pitwall
