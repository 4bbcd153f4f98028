// The friction envelope against the paper's model worked by hand: with no longitudinal force the
// axles give their full lateral capacity, and the strongest braking is where the motor force
// fills the tighter axle's ellipse.
#include "solver/analysis/friction_envelope.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall {
namespace {

// Each axle's largest lateral force: the tyre's peak D N (sin <= 1) and the ellipse's cap
// lambda D N, whichever is smaller.
double lateralCapacity(const VehicleParams& p) {
  const double scale = std::min(1.0, p.ellipse_scale);
  return scale * (p.tire_front.D * p.normalLoadFront() + p.tire_rear.D * p.normalLoadRear());
}

TEST(FrictionEnvelope, LateralLimitIsTheAxlesCapacity) {
  const VehicleParams p = defaultVehicle();
  const FrictionEnvelope e = frictionEnvelope(p, 12.0, 81);
  const double bound = lateralCapacity(p) / p.mass;
  // Never past the capacity; at the sampled command closest to T = 0 within 1%.
  EXPECT_LE(e.max_ay_mps2, bound * (1.0 + 1e-9));
  EXPECT_GT(e.max_ay_mps2, 0.99 * bound);
  // The outline is closed and symmetric: a_y >= 0 going, its mirror image coming back.
  const std::size_t n = e.ax_mps2.size();
  ASSERT_EQ(n, 2u * 81u);
  for (std::size_t k = 0; k < 81; ++k) {
    EXPECT_GE(e.ay_mps2[k], 0.0);
    EXPECT_DOUBLE_EQ(e.ax_mps2[k], e.ax_mps2[n - 1 - k]);
    EXPECT_DOUBLE_EQ(e.ay_mps2[k], -e.ay_mps2[n - 1 - k]);
  }
}

TEST(FrictionEnvelope, StrongestBrakingFillsTheTighterEllipse) {
  const VehicleParams p = defaultVehicle();
  const double v = 10.0;
  const FrictionEnvelope e = frictionEnvelope(p, v);
  // (rho/2 C_m T)^2 <= (lambda D N)^2 on both axles, and T within its box.
  const double cap = p.ellipse_scale * std::min(p.tire_front.D * p.normalLoadFront(),
                                                p.tire_rear.D * p.normalLoadRear());
  const double t_friction = cap / (0.5 * p.ellipse_long_weight * p.motor_force);
  const double t_brake = std::max(p.throttle_min, -t_friction);
  const double t_drive = std::min(p.throttle_max, t_friction);
  const double resistance = p.rolling_resistance + p.drag_coefficient * v * v;
  EXPECT_NEAR(e.min_ax_mps2, (p.motor_force * t_brake - resistance) / p.mass, 1e-6);
  EXPECT_NEAR(e.max_ax_mps2, (p.motor_force * t_drive - resistance) / p.mass, 1e-6);
  // Drag makes the envelope depend on speed: faster, it brakes harder and drives less.
  const FrictionEnvelope fast = frictionEnvelope(p, 20.0);
  EXPECT_LT(fast.min_ax_mps2, e.min_ax_mps2);
  EXPECT_LT(fast.max_ax_mps2, e.max_ax_mps2);
}

TEST(FrictionEnvelope, EveryPointFillsBothEllipses) {
  // The paper's model: each axle's row is (rho/2 C_m T)^2 + F_y^2 <= (lambda D N)^2 on its own,
  // so at the command that gives a_x = (C_m T - resistance) / m the lateral limit is
  // sqrt(cap^2 - share^2) per axle (below the tyre's peak D N, as lambda < 1 here).
  const VehicleParams p = defaultVehicle();
  ASSERT_LT(p.ellipse_scale, 1.0);
  const double v = 10.0;
  const FrictionEnvelope e = frictionEnvelope(p, v, 41);
  const double resistance = p.rolling_resistance + p.drag_coefficient * v * v;
  const double cap_front = p.ellipse_scale * p.tire_front.D * p.normalLoadFront();
  const double cap_rear = p.ellipse_scale * p.tire_rear.D * p.normalLoadRear();
  for (std::size_t k = 0; k < 41; ++k) {
    const double T = (e.ax_mps2[k] * p.mass + resistance) / p.motor_force;
    const double share = 0.5 * p.ellipse_long_weight * p.motor_force * T;
    const double lateral = std::sqrt(std::max(0.0, cap_front * cap_front - share * share)) +
                           std::sqrt(std::max(0.0, cap_rear * cap_rear - share * share));
    // The rows are met to 1e-12, so at the ends (share = cap) sqrt(2e-12) of the capacity.
    EXPECT_NEAR(e.ay_mps2[k], lateral / p.mass, 1e-6 * lateral / p.mass + 5e-5) << "sample " << k;
  }
}

TEST(FrictionEnvelope, RefusesASpeedThatIsNotPositive) {
  EXPECT_THROW(frictionEnvelope(defaultVehicle(), 0.0), std::invalid_argument);
  EXPECT_THROW(frictionEnvelope(defaultVehicle(), std::nan("")), std::invalid_argument);
}

TEST(FrictionEnvelope, SpeedsAreMultiplesOfFiveAtMostSix) {
  EXPECT_EQ(envelopeSpeeds(6.0, 16.0), (std::vector<double>{5.0, 10.0, 15.0}));
  EXPECT_EQ(envelopeSpeeds(0.0, 3.0), (std::vector<double>{5.0}));
  const std::vector<double> wide = envelopeSpeeds(5.0, 80.0);
  EXPECT_LE(wide.size(), 6u);
  EXPECT_EQ(wide.front(), 5.0);
}

}  // namespace
}  // namespace pitwall
