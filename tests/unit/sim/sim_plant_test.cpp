// The plant: RK4 in substeps converges with fourth order, equilibria stay put, the actuators
// stop at their boxes, and the pose conversions invert each other.
#include <cmath>

#include <gtest/gtest.h>

#include "sim_test_support.hpp"
#include "solver/model/constraints.hpp"

namespace pitwall {
namespace {

double maxDifference(const PlantState& a, const PlantState& b) {
  double worst = std::abs(a.s - b.s);
  const auto xa = a.x.toArray(), xb = b.x.toArray();
  for (std::size_t i = 0; i < xa.size(); ++i) worst = std::max(worst, std::abs(xa[i] - xb[i]));
  return worst;
}

TEST(SimPlant, Rk4SubstepsConvergeWithFourthOrder) {
  const Track& track = test::circleTrack();
  const VehicleParams p = defaultVehicle();
  PlantState start;
  start.s = 5.0;
  start.x = {0.2, 0.05, 8.0, 0.1, 0.25, 0.05, 0.1};
  const Input u{0.2, 0.3};  // inside the rate boxes, and delta/T stay inside theirs
  const double duration = 0.5;
  const PlantState reference = stepPlant(track, p, start, u, duration, 4000);
  double previous_error = 0.0;
  for (int substeps : {10, 20, 40}) {
    const double error =
        maxDifference(stepPlant(track, p, start, u, duration, substeps), reference);
    if (previous_error > 0.0) {
      const double ratio = previous_error / error;
      // Halving h divides the error by 2^4 = 16 for a fourth-order method.
      EXPECT_NEAR(std::log2(ratio), 4.0, 0.5) << "substeps " << substeps;
    }
    previous_error = error;
  }
  EXPECT_LT(previous_error, 1e-6);
}

TEST(SimPlant, SteadyCorneringOnACircleStaysPut) {
  const Track& track = test::circleTrack();
  const VehicleParams p = defaultVehicle();
  const PlantState start = test::steadyCornering(track, p, 8.0);
  PlantState state = start;
  for (int step = 0; step < 80; ++step) state = stepPlant(track, p, state, Input{}, 0.025, 10);
  const double sdot = progressRate(start.x, track.curvature(0.0));
  EXPECT_NEAR(state.s, 2.0 * sdot, 1e-3);
  EXPECT_NEAR(state.x.n, 0.0, 2e-3);
  EXPECT_NEAR(state.x.mu, start.x.mu, 1e-4);
  EXPECT_NEAR(state.x.vx, start.x.vx, 1e-4);
  EXPECT_NEAR(state.x.vy, start.x.vy, 1e-4);
  EXPECT_NEAR(state.x.r, start.x.r, 1e-4);
}

TEST(SimPlant, StraightLineCruiseStaysOnTheLine) {
  // Stadium: the straight from s = 0 to 100 m runs along y = -20.
  const Track track = Track::fromCenterline(test::stadium(100.0, 20.0, 1.0, 3.0));
  const VehicleParams p = defaultVehicle();
  PlantState state;
  state.s = 30.0;
  state.x.vx = 10.0;
  state.x.T = (p.rolling_resistance + p.drag_coefficient * 100.0) / p.motor_force;
  for (int step = 0; step < 40; ++step) state = stepPlant(track, p, state, Input{}, 0.025, 10);
  EXPECT_NEAR(state.s, 40.0, 1e-6);
  EXPECT_NEAR(state.x.vx, 10.0, 1e-9);
  // The smoothed straight keeps a trace of curvature (|kappa| ~ 1e-6 /m) leaking from the bends.
  EXPECT_NEAR(state.x.n, 0.0, 1e-4);
  EXPECT_NEAR(state.x.mu, 0.0, 1e-4);
  EXPECT_NEAR(state.x.vy, 0.0, 1e-9);
  EXPECT_NEAR(state.x.r, 0.0, 1e-9);
}

TEST(SimPlant, ActuatorsSaturateAtTheirBoxes) {
  const Track& track = test::circleTrack();
  const VehicleParams p = defaultVehicle();
  PlantState state = test::steadyCornering(track, p, 8.0);
  const double delta0 = state.x.delta, t0 = state.x.T;
  // One period at a rate far beyond the box moves delta by the box rate only.
  const PlantState one = stepPlant(track, p, state, Input{100.0, -100.0}, 0.025, 10);
  EXPECT_NEAR(one.x.delta - delta0, 0.025 * p.steering_rate_max, 1e-12);
  EXPECT_NEAR(one.x.T - t0, -0.025 * p.throttle_rate_max, 1e-12);
  // Held long enough, the angles stop at their end stops.
  for (int step = 0; step < 20; ++step)
    state = stepPlant(track, p, state, {100.0, 100.0}, 0.025, 10);
  EXPECT_DOUBLE_EQ(state.x.delta, p.steering_max);
  EXPECT_DOUBLE_EQ(state.x.T, p.throttle_max);
}

TEST(SimPlant, PoseConversionsInvertEachOther) {
  const Track& track = test::circleTrack();
  PlantState state;
  state.s = 47.0;
  state.x = {0.7, -0.2, 9.0, 0.3, 0.2, 0.05, 0.2};
  const CarState car = carStateFromPlant(track, state, 1.5);
  EXPECT_DOUBLE_EQ(car.time, 1.5);
  const PlantState back = plantFromCarState(track, car);
  EXPECT_NEAR(back.s, state.s, 1e-9);
  EXPECT_NEAR(back.x.n, state.x.n, 1e-9);
  EXPECT_NEAR(back.x.mu, state.x.mu, 1e-9);
  EXPECT_EQ(back.x.vx, state.x.vx);
}

TEST(SimPlant, TrackViolationIsTheWorstCornerOfTrackConstraints) {
  const Track& track = test::circleTrack();
  const VehicleParams p = defaultVehicle();
  for (double n : {-2.5, -0.5, 0.0, 1.0, 2.6}) {
    for (double mu : {-0.6, -0.1, 0.0, 0.3, 1.2}) {
      PlantState state;
      state.s = 12.0;
      state.x.n = n;
      state.x.mu = mu;
      const auto c = trackConstraints(p, state.x);
      const double expected = std::max(std::max(c[0], c[1]) - track.widthLeft(12.0),
                                       std::max(c[2], c[3]) - track.widthRight(12.0));
      bool left = false;
      EXPECT_NEAR(trackViolation(track, p, state, &left), expected, 1e-12);
      if (n > 0.5) {
        EXPECT_TRUE(left);
      }
      if (n < -0.5) {
        EXPECT_FALSE(left);
      }
    }
  }
}

}  // namespace
}  // namespace pitwall
