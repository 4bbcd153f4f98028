#include "solver/sim/sim_plant.hpp"

#include "solver/sim/actuators.hpp"
#include "solver/sim/full_plant_dynamics.hpp"

namespace pitwall {
namespace {

// The paper's model: delta and T are states integrated from the rates, no actuator dynamics.
class ModelPlant final : public SimPlant {
 public:
  ModelPlant(const Track& track, const VehicleParams& p, const PlantState& start, double h)
      : track_(track), p_(p), state_(start), h_(h) {}
  void substep(const Input& rates) override {
    state_ = rk4PlantStep(track_, p_, state_, rates, h_);
  }
  const PlantState& state() const override { return state_; }
  CarState sensed(double time) const override { return carStateFromPlant(track_, state_, time); }

 private:
  const Track& track_;
  const VehicleParams& p_;
  PlantState state_;
  double h_;
};

// Actuators first (exact over the substep), then the body with them held.
class FullPlant final : public SimPlant {
 public:
  FullPlant(const Track& track, const VehicleParams& p, const PlantState& start, double h)
      : track_(track), p_(p), actuators_(p, h), state_(start), h_(h) {
    clampActuators(p_, state_.x);
    actuators_.reset(state_.x.delta, state_.x.T);
  }
  void substep(const Input& rates) override {
    actuators_.step(rates);
    state_.x.delta = actuators_.steering();
    state_.x.T = actuators_.throttle();
    state_ = rk4FullPlantStep(track_, p_, state_, h_);
  }
  const PlantState& state() const override { return state_; }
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

std::unique_ptr<SimPlant> makeSimPlant(PlantKind kind, const Track& track, const VehicleParams& p,
                                       const PlantState& start, double h) {
  if (kind == PlantKind::Full) return std::make_unique<FullPlant>(track, p, start, h);
  return std::make_unique<ModelPlant>(track, p, start, h);
}

}  // namespace pitwall
