// State-estimation latency: the controller gets the state of `latency` ago.
#include <gtest/gtest.h>

#include "solver/sim/measurement_delay.hpp"

namespace pitwall {
namespace {

TEST(MeasurementDelay, HandsOutTheStateOfLatencyAgo) {
  MeasurementDelay delay(0.01, 0.0025);  // 4 substeps
  EXPECT_EQ(delay.delaySubsteps(), 4);
  CarState car;
  car.x = -1.0;
  delay.reset(car);
  for (int k = 0; k < 12; ++k) {
    car.x = k;
    delay.push(car);
    EXPECT_EQ(delay.delayed().x, k >= 4 ? k - 4 : -1.0) << "after push " << k;
  }
}

TEST(MeasurementDelay, ZeroLatencyIsTheLatestState) {
  MeasurementDelay delay(0.0, 0.0025);
  CarState car;
  delay.reset(car);
  car.vx = 7.0;
  delay.push(car);
  EXPECT_EQ(delay.delayed().vx, 7.0);
}

}  // namespace
}  // namespace pitwall
