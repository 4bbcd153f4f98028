// Both plants cap the motor force at the power limit, as a car's inverter does: against the
// closed form of the paper's model on a straight at full power, and the full plant against
// itself at the command the limit lets through.
#include <gtest/gtest.h>

#include "sim_test_support.hpp"
#include "solver/model/powertrain.hpp"
#include "solver/sim/full_plant_dynamics.hpp"
#include "solver/sim/plant.hpp"

namespace pitwall {
namespace {

const Track& straightTrack() {
  static const Track track = Track::fromCenterline(test::stadium(200.0, 20.0, 1.0, 3.0));
  return track;
}

TEST(PlantPowerLimit, TheModelPlantAcceleratesWithEtaPOverV) {
  const VehicleParams p = defaultVehicle();
  PlantState state;
  state.s = 100.0;  // mid-straight
  state.x.vx = 25.0;
  state.x.T = 1.0;
  const PlantState d = plantDerivative(straightTrack(), p, state, Input{});
  const double drive = 0.85 * 80e3 / 25.0;  // 2720 N, not the 5000 N of T = 1
  EXPECT_NEAR(d.x.vx, (drive - p.rolling_resistance - p.drag_coefficient * 625.0) / p.mass, 1e-6);
  VehicleParams unlimited = p;
  unlimited.max_power_kw = 0.0;
  const PlantState free = plantDerivative(straightTrack(), unlimited, state, Input{});
  EXPECT_NEAR(free.x.vx, (5000.0 - p.rolling_resistance - p.drag_coefficient * 625.0) / p.mass,
              1e-6);
  // Below the speed where the limit binds (13.6 m/s at T = 1) nothing changes.
  state.x.vx = 10.0;
  EXPECT_DOUBLE_EQ(plantDerivative(straightTrack(), p, state, Input{}).x.vx,
                   plantDerivative(straightTrack(), unlimited, state, Input{}).x.vx);
}

TEST(PlantPowerLimit, TheFullPlantDrivesWithTheCommandTheLimitLetsThrough) {
  const VehicleParams p = defaultVehicle();
  const State full_throttle{0.0, 0.0, 25.0, 0.0, 0.0, 0.0, 1.0};
  State let_through = full_throttle;
  let_through.T = 0.85 * 80e3 / 25.0 / p.motor_force;
  const PlantState capped = fullPlantDerivative(p, full_throttle, 0.0);
  EXPECT_NEAR(capped.x.vx, fullPlantDerivative(p, let_through, 0.0).x.vx, 1e-9);
  VehicleParams unlimited = p;
  unlimited.max_power_kw = 0.0;
  EXPECT_GT(fullPlantDerivative(unlimited, full_throttle, 0.0).x.vx, capped.x.vx + 5.0);
}

}  // namespace
}  // namespace pitwall
