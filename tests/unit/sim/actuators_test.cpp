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

// A step of `size` in the steering command: one substep at rate size / h, then hold.
void stepSteering(Actuators& a, double size) {
  a.step({size / kH, 0.0});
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
  for (int k = 1; k < 20; ++k) a.step({});
  EXPECT_NEAR(a.steering(), 0.1 * (1.0 - std::exp(-1.0)), 1e-9);
  for (int k = 0; k < 400; ++k) a.step({});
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
    a.step({});
    EXPECT_EQ(a.steering(), 0.0) << "substep " << k;
  }
  a.step({});  // the 11th substep: the command arrives, and with no lag it is followed at once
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
  for (int k = 1; k < 20; ++k) a.step({});
  EXPECT_NEAR(a.steering(), 2.0 * 20 * kH, 1e-12);  // 0.1 rad after 50 ms at 2 rad/s
}

TEST(Actuators, MotorLagHasItsTimeConstantAndTheCommandIsBoxed) {
  VehicleParams p = defaultVehicle();
  p.plant.motor_time_constant = 0.02;
  Actuators a(p, kH);
  a.reset(0.0, 0.0);
  a.step({0.0, 0.5 / kH});
  for (int k = 1; k < 8; ++k) a.step({});  // 20 ms
  EXPECT_NEAR(a.throttle(), 0.5 * (1.0 - std::exp(-1.0)), 1e-9);
  a.step({0.0, 10.0 / kH});
  EXPECT_EQ(a.commandedThrottle(), p.throttle_max);
}

}  // namespace
}  // namespace pitwall
