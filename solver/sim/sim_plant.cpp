#include "solver/sim/sim_plant.hpp"

#include "solver/sim/actuators.hpp"
#include "solver/sim/full_plant_dynamics.hpp"

namespace pitwall {
namespace {

// The controller's model (car or paper, SimPlantSetup::model) without the actuators' lags:
// delta and T are states integrated from the rates. Given targets, it reaches them at a constant
// rate over the period (within the rate boxes).
VehicleParams modelPlantVehicle(const VehicleParams& p, ModelKind model) {
  VehicleParams v = withModel(p, model);
  v.model_steering_lag = 0.0;
  v.model_motor_lag = 0.0;
  return v;
}

class ModelPlant final : public SimPlant {
 public:
  ModelPlant(const SimPlantSetup& setup, const Track& track, const VehicleParams& p,
             const PlantState& start)
      : setup_(setup), track_(track), p_(modelPlantVehicle(p, setup.model)), state_(start) {}
  void command(const ActuatorCommand& c) override {
    rates_ = c.rates;
    if (setup_.actuator == ActuatorInput::Targets) {
      rates_ = saturateInputRates(p_, {(c.delta_target - state_.x.delta) / setup_.period_s,
                                       (c.T_target - state_.x.T) / setup_.period_s});
    }
  }
  void substep() override { state_ = rk4PlantStep(track_, p_, state_, rates_, setup_.substep_s); }
  const PlantState& state() const override { return state_; }
  CarState sensed(double time) const override { return carStateFromPlant(track_, state_, time); }

 private:
  SimPlantSetup setup_;
  const Track& track_;
  VehicleParams p_;
  PlantState state_;
  Input rates_;
};

// Actuators first (exact over the substep), then the body with them held.
class FullPlant final : public SimPlant {
 public:
  FullPlant(const SimPlantSetup& setup, const Track& track, const VehicleParams& p,
            const PlantState& start)
      : track_(track),
        p_(p),
        actuators_(p, setup.substep_s, setup.actuator),
        state_(start),
        h_(setup.substep_s) {
    clampActuators(p_, state_.x);
    actuators_.reset(state_.x.delta, state_.x.T);
  }
  void command(const ActuatorCommand& c) override { actuators_.command(c); }
  void substep() override {
    actuators_.step();
    state_.x.delta = actuators_.steering();
    state_.x.T = actuators_.throttle();
    state_ = rk4FullPlantStep(track_, p_, state_, h_);
  }
  const PlantState& state() const override { return state_; }
  // The steering angle at the wheels (an encoder) and T as the car commands its motor: the ECU's
  // integral of the rates, or the last target received.
  CarState sensed(double time) const override {
    CarState car = carStateFromPlant(track_, state_, time);
    car.T = actuators_.commandedThrottle();
    return car;
  }

 private:
  const Track& track_;
  const VehicleParams& p_;
  Actuators actuators_;
  PlantState state_;
  double h_;
};

}  // namespace

std::unique_ptr<SimPlant> makeSimPlant(const SimPlantSetup& setup, const Track& track,
                                       const VehicleParams& p, const PlantState& start) {
  if (setup.kind == PlantKind::Full) return std::make_unique<FullPlant>(setup, track, p, start);
  return std::make_unique<ModelPlant>(setup, track, p, start);
}

}  // namespace pitwall
