// The low-speed branch (solver/model/low_speed_branch.hpp) against figures worked out by hand:
// above its dynamic speed it is the paper's model bit for bit; at standstill it is finite and a
// car without throttle stays put; the throttle accelerates it by (C_m T - C_r0 - C_r2 v^2) over
// the mass; yaw rate and side speed follow the kinematic bicycle's; and the blend is continuous
// in value and exact in its Jacobian (what the MPC linearises).
#include <cmath>

#include <gtest/gtest.h>

#include "solver/model/jet.hpp"
#include "solver/model/low_speed_branch.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall {
namespace {

State derivative(const VehicleParams& p, const State& x, const Input& u, double kappa = 0.05) {
  return lowSpeedTimeDerivative(p, lowSpeedBranchOf(p), x, u, kappa);
}

TEST(LowSpeedBranch, SpeedsFollowTheVehiclesSlipAngleFloor) {
  VehicleParams p = defaultVehicle();
  EXPECT_EQ(lowSpeedBranchOf(p).v_kinematic, p.vx_min);
  EXPECT_EQ(lowSpeedBranchOf(p).v_dynamic, p.vx_min + 3.0);
  p.vx_min = 0.1;  // a floor too low to evaluate the tyres at is raised
  EXPECT_EQ(lowSpeedBranchOf(p).v_kinematic, 0.5);
}

TEST(LowSpeedBranch, AboveTheDynamicSpeedItIsThePapersModel) {
  const VehicleParams p = defaultVehicle();
  const State x{0.2, 0.05, lowSpeedBranchOf(p).v_dynamic, 0.3, 0.4, 0.1, 0.2};
  const Input u{0.5, -1.0};
  const State a = derivative(p, x, u);
  const State b = timeDerivative(p, x, u, 0.05);
  EXPECT_EQ(a.toArray(), b.toArray());
}

TEST(LowSpeedBranch, AStandingCarWithoutThrottleStaysPut) {
  const VehicleParams p = defaultVehicle();
  for (const double T : {0.0, -1.0}) {
    const State d = derivative(p, State{0.0, 0.0, 0.0, 0.0, 0.0, 0.3, T}, Input{});
    for (double v : d.toArray()) EXPECT_EQ(v, 0.0) << "T = " << T;
  }
}

TEST(LowSpeedBranch, ThrottleAcceleratesAndBrakingFadesOutAtStandstill) {
  const VehicleParams p = defaultVehicle();
  const LowSpeedBranch b = lowSpeedBranchOf(p);
  // The rolling car's longitudinal force at the floor speed: C_m T - C_r0 - C_r2 v_k^2.
  const auto force = [&](double T) {
    return p.motor_force * T - p.rolling_resistance -
           p.drag_coefficient * b.v_kinematic * b.v_kinematic;
  };
  const State go = derivative(p, State{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.3}, Input{});
  EXPECT_NEAR(go.vx, force(0.3) / p.mass, 1e-12);
  // Braking at half the floor speed decelerates at half the rolling car's rate.
  const State brake = derivative(p, State{0.0, 0.0, 0.5 * b.v_kinematic, 0.0, 0.0, 0.0, -1.0}, {});
  EXPECT_NEAR(brake.vx, 0.5 * force(-1.0) / p.mass, 1e-9);
  EXPECT_LT(brake.vx, 0.0);
}

TEST(LowSpeedBranch, YawRateAndSideSpeedFollowTheKinematicBicycle) {
  const VehicleParams p = defaultVehicle();
  const LowSpeedBranch b = lowSpeedBranchOf(p);
  const double v = 0.5 * b.v_kinematic;
  const double delta = 0.2;
  const Input u{1.0, 0.0};
  const State x{0.0, 0.0, v, 0.0, 0.0, delta, 0.1};
  const State d = derivative(p, x, u);
  const double L = p.wheelbase();
  const double r_kin = v * std::tan(delta) / L;
  const double r_kin_rate =
      (d.vx * std::tan(delta) + v * (1.0 + std::tan(delta) * std::tan(delta)) * u.steer_rate) / L;
  EXPECT_NEAR(d.r, r_kin_rate + r_kin / b.relaxation_s, 1e-12);
  EXPECT_NEAR(d.vy, p.lr * (r_kin_rate + r_kin / b.relaxation_s), 1e-12);
  // A car on the kinematic yaw rate keeps only its rate of change.
  State rolling = x;
  rolling.r = r_kin;
  rolling.vy = p.lr * r_kin;
  EXPECT_NEAR(derivative(p, rolling, u).r, r_kin_rate, 1e-12);
  EXPECT_EQ(d.delta, u.steer_rate);
}

TEST(LowSpeedBranch, TheBlendIsContinuousAtBothEnds) {
  const VehicleParams p = defaultVehicle();
  const LowSpeedBranch b = lowSpeedBranchOf(p);
  for (const double v : {b.v_kinematic, b.v_dynamic}) {
    const State below = derivative(p, State{0.1, 0.02, v - 1e-9, 0.1, 0.2, 0.1, 0.2}, {0.3, 0.5});
    const State above = derivative(p, State{0.1, 0.02, v + 1e-9, 0.1, 0.2, 0.1, 0.2}, {0.3, 0.5});
    const auto a = below.toArray();
    const auto c = above.toArray();
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], c[i], 1e-5) << v << " row " << i;
  }
}

TEST(LowSpeedBranch, JacobianInTheBlendMatchesFiniteDifferences) {
  using J = Jet<State::kSize>;
  const VehicleParams p = defaultVehicle();
  const LowSpeedBranch b = lowSpeedBranchOf(p);
  const State x{0.1, 0.02, 0.5 * (b.v_kinematic + b.v_dynamic), 0.1, 0.3, 0.1, 0.2};
  const Input u{0.3, 0.5};
  const auto a = x.toArray();
  std::array<J, State::kSize> jets;
  for (int i = 0; i < State::kSize; ++i) jets[i] = J::variable(a[i], i);
  const ModelState<J> xj = ModelState<J>::fromArray(jets);
  const auto d =
      lowSpeedTimeDerivative(p, b, xj, ModelInput<J>{J(u.steer_rate), J(u.throttle_rate)}, 0.05)
          .toArray();
  for (int j = 0; j < State::kSize; ++j) {
    auto plus = a, minus = a;
    const double h = 1e-6;
    plus[j] += h;
    minus[j] -= h;
    const auto dp = derivative(p, State::fromArray(plus), u).toArray();
    const auto dm = derivative(p, State::fromArray(minus), u).toArray();
    for (int i = 0; i < State::kSize; ++i) {
      EXPECT_NEAR(d[i].g[j], (dp[i] - dm[i]) / (2.0 * h), 1e-5 * (1.0 + std::abs(d[i].g[j])))
          << "d row " << i << " / d x " << j;
    }
  }
}

}  // namespace
}  // namespace pitwall
