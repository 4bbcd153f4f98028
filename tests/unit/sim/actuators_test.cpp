// The `full` plant's actuators: the steering lag reaches 1 - 1/e of a step after one time
// constant, the dead time holds a command back by the right number of substeps, the rate limit
// caps the slew, the motor lag has its own time constant.
#include <cmath>

#include <gtest/gtest.h>

#include "solver/sim/actuators.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall {
namespace {

constexpr double kH = 0.0025;  // the simulator's substep (25 ms / 10)

// One substep with these rates (the ECU integrates them).
void stepWith(Actuators& a, const Input& rates) {
  a.command({rates, 0.0, 0.0});
  a.step();
}

// A step of `size` in the steering command: one substep at rate size / h, then hold.
void stepSteering(Actuators& a, double size) {
  stepWith(a, {size / kH, 0.0});
}

TEST(Actuators, SteeringLagHasItsTimeConstant) {
  VehicleParams p = defaultVehicle();
  p.plant.steering_dead_time = 0.0;
  p.plant.steering_time_constant = 0.05;
  p.plant.steering_rate_limit = 50.0;  // not the limiting factor
  Actuators a(p, kH);
  a.reset(0.0, 0.0);
  stepSteering(a, 0.1);
  EXPECT_NEAR(a.commandedSteering(), 0.1, 1e-12);
  // 20 substeps = 50 ms = one time constant after the step (the first substep included).
  for (int k = 1; k < 20; ++k) stepWith(a, {});
  EXPECT_NEAR(a.steering(), 0.1 * (1.0 - std::exp(-1.0)), 1e-9);
  for (int k = 0; k < 400; ++k) stepWith(a, {});
  EXPECT_NEAR(a.steering(), 0.1, 1e-9);
}

TEST(Actuators, DeadTimeDelaysByItsNumberOfSubsteps) {
  VehicleParams p = defaultVehicle();
  p.plant.steering_dead_time = 0.025;  // 10 substeps
  p.plant.steering_time_constant = 0.0;
  p.plant.steering_rate_limit = 50.0;
  Actuators a(p, kH);
  a.reset(0.0, 0.0);
  EXPECT_EQ(a.deadTimeSubsteps(), 10);
  stepSteering(a, 0.05);
  for (int k = 1; k < 10; ++k) {
    stepWith(a, {});
    EXPECT_EQ(a.steering(), 0.0) << "substep " << k;
  }
  stepWith(a, {});  // the 11th substep: the command arrives, and with no lag it is followed at once
  EXPECT_NEAR(a.steering(), 0.05, 1e-12);
}

TEST(Actuators, SteeringRateLimitCapsTheSlew) {
  VehicleParams p = defaultVehicle();
  p.plant.steering_dead_time = 0.0;
  p.plant.steering_time_constant = 0.0;
  p.plant.steering_rate_limit = 2.0;
  Actuators a(p, kH);
  a.reset(0.0, 0.0);
  stepSteering(a, 0.2);
  for (int k = 1; k < 20; ++k) stepWith(a, {});
  EXPECT_NEAR(a.steering(), 2.0 * 20 * kH, 1e-12);  // 0.1 rad after 50 ms at 2 rad/s
}

TEST(Actuators, MotorLagHasItsTimeConstantAndTheCommandIsBoxed) {
  VehicleParams p = defaultVehicle();
  p.plant.motor_time_constant = 0.02;
  Actuators a(p, kH);
  a.reset(0.0, 0.0);
  stepWith(a, {0.0, 0.5 / kH});
  for (int k = 1; k < 8; ++k) stepWith(a, {});  // 20 ms
  EXPECT_NEAR(a.throttle(), 0.5 * (1.0 - std::exp(-1.0)), 1e-9);
  stepWith(a, {0.0, 10.0 / kH});
  EXPECT_EQ(a.commandedThrottle(), p.throttle_max);
}

// Targets: the set points are the controller's, held until the next command; the steering motor
// receives them one dead time late and follows through its lag; T reported is the set point.
TEST(Actuators, TargetsAreHeldSetPointsBehindTheDeadTime) {
  VehicleParams p = defaultVehicle();
  p.plant.steering_dead_time = 0.025;  // 10 substeps
  p.plant.steering_time_constant = 0.0;
  p.plant.steering_rate_limit = 50.0;
  Actuators a(p, kH, ActuatorInput::Targets);
  a.reset(0.0, 0.0);
  // Rates that disagree with the targets: a targets actuator never integrates them.
  a.command({{-3.0, -10.0}, 0.05, 0.4});
  for (int k = 0; k < 10; ++k) {
    a.step();
    EXPECT_EQ(a.steering(), 0.0) << "substep " << k;
    EXPECT_EQ(a.commandedSteering(), 0.05);
    EXPECT_EQ(a.commandedThrottle(), 0.4);
  }
  a.step();  // the 11th substep: the target arrives, and with no lag it is followed at once
  EXPECT_NEAR(a.steering(), 0.05, 1e-12);
  // Beyond the lock or the throttle range a target is clamped like any command.
  a.command({{}, 2.0, 3.0});
  a.step();
  EXPECT_EQ(a.commandedSteering(), p.steering_max);
  EXPECT_EQ(a.commandedThrottle(), p.throttle_max);
}

TEST(Actuators, TargetsThroughTheLagReachOneOverEAfterATimeConstant) {
  VehicleParams p = defaultVehicle();
  p.plant.steering_dead_time = 0.0;
  p.plant.steering_time_constant = 0.05;
  p.plant.steering_rate_limit = 50.0;
  Actuators a(p, kH, ActuatorInput::Targets);
  a.reset(0.0, 0.0);
  a.command({{}, 0.1, 0.0});
  for (int k = 0; k < 20; ++k) a.step();  // 50 ms
  EXPECT_NEAR(a.steering(), 0.1 * (1.0 - std::exp(-1.0)), 1e-9);
}

}  // namespace
}  // namespace pitwall
