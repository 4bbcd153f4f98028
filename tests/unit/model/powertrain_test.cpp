// The powertrain limit and the accumulator power (solver/model/powertrain.hpp) against their
// closed forms, the vehicle file's keys for them, and the smoothing's stated bound.
#include <cmath>

#include <gtest/gtest.h>

#include "solver/model/jet.hpp"
#include "solver/model/powertrain.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/vehicle_json.hpp"

namespace pitwall {
namespace {

TEST(Powertrain, TheDefaultCarHasTheFsLimitAndAFileWithoutTheKeysKeepsIt) {
  const VehicleParams v = defaultVehicle();
  EXPECT_DOUBLE_EQ(v.max_power_kw, 80.0);
  EXPECT_DOUBLE_EQ(v.drivetrain_efficiency, 0.85);
  EXPECT_DOUBLE_EQ(v.regen_efficiency, 0.0);
  EXPECT_TRUE(v.hasPowerLimit());
  const VehicleParams file = parseVehicleJson(R"({"name": "old file", "mass_kg": 200})");
  EXPECT_DOUBLE_EQ(file.max_power_kw, 80.0);
  EXPECT_FALSE(parseVehicleJson(R"({"max_power_kw": 0})").hasPowerLimit());
  const VehicleParams back = parseVehicleJson(vehicleToJson(v).dump());
  EXPECT_DOUBLE_EQ(back.max_power_kw, 80.0);
  EXPECT_DOUBLE_EQ(back.drivetrain_efficiency, 0.85);
}

TEST(Powertrain, TheDriveForceIsBoundedByEtaPOverV) {
  const VehicleParams v = defaultVehicle();
  // 0.85 * 80 kW at 20 m/s.
  EXPECT_NEAR(powerLimitedDriveForce(v, 20.0), 3400.0, 1e-9);
  EXPECT_NEAR(powerLimitedMotorForce(v, 5000.0, 20.0), 3400.0, 1e-9);
  EXPECT_DOUBLE_EQ(powerLimitedMotorForce(v, 2000.0, 20.0), 2000.0);
  EXPECT_DOUBLE_EQ(powerLimitedMotorForce(v, -5000.0, 20.0), -5000.0);  // braking is not capped
  EXPECT_NEAR(powerLimitedThrottle(v, 1.0, 20.0), 3400.0 / 5000.0, 1e-12);
  EXPECT_DOUBLE_EQ(powerLimitedThrottle(v, 1.0, 0.0), 1.0);  // at rest nothing is drawn
  VehicleParams unlimited = v;
  unlimited.max_power_kw = 0.0;
  EXPECT_DOUBLE_EQ(powerLimitedMotorForce(unlimited, 5000.0, 30.0), 5000.0);
}

TEST(Powertrain, ThePowerRowIsWheelPowerOverEtaPAndItsDerivativeIsExact) {
  const VehicleParams v = defaultVehicle();
  using J = Jet<2>;
  const J force = J::variable(3000.0, 0);
  const J speed = J::variable(25.0, 1);
  const J row = powerLimitRow(v, force * speed);
  const double cap = 0.85 * 80e3;
  EXPECT_NEAR(row.v, 3000.0 * 25.0 / cap, 1e-12);
  EXPECT_NEAR(row.g[0], 25.0 / cap, 1e-15);
  EXPECT_NEAR(row.g[1], 3000.0 / cap, 1e-15);
}

TEST(Powertrain, TheSmoothAccumulatorPowerStaysWithinItsStatedBound) {
  VehicleParams v = defaultVehicle();
  v.regen_efficiency = 0.6;
  const double bound = 0.5 * (1.0 / v.drivetrain_efficiency - v.regen_efficiency) *
                       v.accumulator_kink_w;
  double worst = 0.0;
  for (double w = -60e3; w <= 60e3; w += 37.0) {
    const double exact = accumulatorPowerExact(v, w);
    const double smooth = accumulatorPower(v, w);
    EXPECT_GE(smooth, exact - 1e-9) << w;  // never below: a budget on it holds for the exact one
    worst = std::max(worst, smooth - exact);
  }
  EXPECT_LE(worst, bound + 1e-9);
  EXPECT_GT(worst, 0.5 * bound);  // the bound is where the kink is, not a loose one
  EXPECT_NEAR(accumulatorPowerExact(v, 20e3), 20e3 / 0.85, 1e-9);
  EXPECT_NEAR(accumulatorPowerExact(v, -20e3), -0.6 * 20e3, 1e-9);
  EXPECT_NEAR(accumulatorPower(v, 20e3), 20e3 / 0.85, 1.0);  // (1/eta - eta_r) w^2 / (4 P_w) = 0.65 W
}

}  // namespace
}  // namespace pitwall
