#include "solver/identify/motion_samples.hpp"

#include <gtest/gtest.h>

namespace pitwall {
namespace {

std::vector<SimLogRow> quadraticLog(int rows, double dt) {
  std::vector<SimLogRow> log;
  for (int k = 0; k < rows; ++k) {
    SimLogRow row;
    row.time = k * dt;
    const double t = row.time;
    row.vx = 10.0 + 2.0 * t - 0.5 * t * t;
    row.vy = 0.3 * t * t;
    row.r = -0.1 + 0.4 * t;
    log.push_back(row);
  }
  return log;
}

TEST(MotionSamples, ExactOnAQuadraticInTime) {
  const std::vector<SimLogRow> log = quadraticLog(20, 0.025);
  const std::vector<MotionSample> samples = motionSamples(log);
  ASSERT_EQ(samples.size(), 16u);  // two rows at each end have no centred window
  for (const MotionSample& m : samples) {
    EXPECT_NEAR(m.dvx, 2.0 - m.time, 1e-9) << "t = " << m.time;
    EXPECT_NEAR(m.dvy, 0.6 * m.time, 1e-9);
    EXPECT_NEAR(m.dr, 0.4, 1e-9);
  }
}

TEST(MotionSamples, SlowRowsAndUnevenWindowsGiveNoSample) {
  std::vector<SimLogRow> log = quadraticLog(20, 0.025);
  log[10].time += 0.01;  // a late message: every window over it is uneven
  log[3].vx = 1.0;       // standing still at row 3
  const std::vector<MotionSample> samples = motionSamples(log);
  for (const MotionSample& m : samples) {
    EXPECT_GT(m.vx, 3.0);
    EXPECT_TRUE(m.time < 0.2 || m.time > 0.32) << "window over the late row at t = " << m.time;
  }
  EXPECT_EQ(samples.size(), 16u - 1u - 5u);
  EXPECT_TRUE(motionSamples(quadraticLog(4, 0.025)).empty());
}

}  // namespace
}  // namespace pitwall
