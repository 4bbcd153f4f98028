// MPC-Curv and the simulator's plants under the power limit (solver/model/powertrain.hpp), on
// FSG with a car whose 30 kW bind on every straight: the closed loop on the full plant still
// laps near the LTO's power-limited line, and the controller's commands stay within the limit
// (the plant would cap them anyway; the commands show that the plan knows it), which they do not
// when the controller plans without it.
#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "solver/lto/lto_solver.hpp"
#include "solver/model/powertrain.hpp"
#include "solver/mpc/closed_loop.hpp"
#include "solver/mpc/mpc_options.hpp"
#include "solver/raceline/race_line.hpp"
#include "tests/unit/mpc/fsg_fixture.hpp"

namespace pitwall {
namespace {

using test::fsg;

VehicleParams thirtyKilowattCar() {
  VehicleParams v = fsg().vehicle;
  v.max_power_kw = 30.0;
  return v;
}

const LtoResult& powerLimitedLine() {
  static const LtoResult lto = [] {
    LtoOptions o;
    o.nodes = defaultLtoNodes(fsg().track, o.scheme);
    o.sensitivities = false;
    return solveLto(fsg().track, thirtyKilowattCar(), o);
  }();
  return lto;
}

ClosedLoopOptions fullPlant(ActuatorInput actuator) {
  return test::fullPlantLap(actuator, 60.0);
}

// The largest commanded wheel power over the limit's eta P_max, over the logged steps.
double largestPowerShare(const VehicleParams& car, const SimResult& r) {
  double worst = 0.0;
  for (const SimLogRow& row : r.log) {
    worst = std::max(worst, powerLimitRow(car, car.motor_force * row.T * row.vx));
  }
  return worst;
}

void expectLapWithinTheLimit(ActuatorInput actuator) {
  const VehicleParams car = thirtyKilowattCar();
  const LtoResult& lto = powerLimitedLine();
  ASSERT_TRUE(lto.solved()) << lto.message;
  const SimResult r =
      runClosedLoop(fsg().track, car, raceLineFromResult(lto), fullPlant(actuator));
  ASSERT_EQ(r.status, SimStatus::Completed) << r.message;
  ASSERT_EQ(r.lap_times_s.size(), 1u);
  EXPECT_LE(r.max_track_violation_m, SimOptions{}.off_track_tolerance_m);
  // The full plant's gap to the LTO at 80 kW is 6-13% (mpc_closed_loop_test.cpp).
  EXPECT_LT(r.lap_times_s[0], 1.15 * lto.lap_time_s);
  const double share = largestPowerShare(car, r);
  EXPECT_LT(share, 1.05) << "the commands ask for more power than the car has";
  ::testing::Test::RecordProperty("lap_time_s", std::to_string(r.lap_times_s[0]));
  ::testing::Test::RecordProperty("lto_lap_time_s", std::to_string(lto.lap_time_s));
  ::testing::Test::RecordProperty("largest_power_share", std::to_string(share));
}

TEST(MpcPowerLimit, FullPlantLapOnFsgWithRatesStaysWithinTheLimit) {
  expectLapWithinTheLimit(ActuatorInput::Rates);
}

TEST(MpcPowerLimit, FullPlantLapOnFsgWithTargetsStaysWithinTheLimit) {
  expectLapWithinTheLimit(ActuatorInput::Targets);
}

TEST(MpcPowerLimit, AControllerWithoutTheLimitAsksForMore) {
  const VehicleParams car = thirtyKilowattCar();
  VehicleParams unaware = car;
  unaware.max_power_kw = 0.0;
  const LtoResult& lto = powerLimitedLine();
  ASSERT_TRUE(lto.solved()) << lto.message;
  ClosedLoopOptions o = fullPlant(ActuatorInput::Rates);
  o.plant_vehicle = car;  // the plant caps the force as the car's inverter does
  const SimResult r = runClosedLoop(fsg().track, unaware, raceLineFromResult(lto), o);
  EXPECT_GT(largestPowerShare(car, r), 1.2);
}

}  // namespace
}  // namespace pitwall
