#pragma once

// The plant the simulator integrates, behind one interface: the paper's model (`model`) or the
// higher-fidelity car (`full`, full_plant_dynamics.hpp + actuators.hpp).

#include <memory>

#include "solver/sim/car_state.hpp"
#include "solver/sim/plant.hpp"
#include "solver/sim/plant_kind.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

class SimPlant {
 public:
  virtual ~SimPlant() = default;
  // One substep of the fixed length given at construction, the (saturated) rates held.
  virtual void substep(const Input& rates) = 0;
  // The body; x.delta and x.T are the actual steering angle and motor command.
  virtual const PlantState& state() const = 0;
  // What the car's sensors and ECU report, before estimation noise and latency: the body's pose
  // and velocities, the steering angle at the wheels (an encoder) and T as the ECU commands it
  // (no torque sensor).
  virtual CarState sensed(double time) const = 0;
};

// start: the initial body state (delta, T also the initial commands); h: the substep [s].
std::unique_ptr<SimPlant> makeSimPlant(PlantKind kind, const Track& track, const VehicleParams& p,
                                       const PlantState& start, double h);

}  // namespace pitwall
