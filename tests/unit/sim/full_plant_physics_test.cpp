// The `full` plant's physics against figures computed by hand, and against the other plant:
// with every added term switched off it is the paper's model.
#include <cmath>

#include <gtest/gtest.h>

#include "sim_test_support.hpp"
#include "solver/model/magic_formula.hpp"
#include "solver/sim/combined_slip.hpp"
#include "solver/sim/full_plant_dynamics.hpp"
#include "solver/sim/wheel_loads.hpp"

namespace pitwall {
namespace {

// Every term the paper's model does not have, off.
VehicleParams modelLikeCar() {
  VehicleParams p = defaultVehicle();
  p.plant.downforce_coefficient = 0.0;
  p.plant.drag_coefficient = p.drag_coefficient;
  p.plant.cog_height = 0.0;
  p.plant.tire_E = 0.0;
  p.plant.wheel_inertia = 0.0;
  p.torque_vectoring_gain = 0.0;  // the model's moment is free, the plant's comes from the tyres
  return p;
}

TEST(FullPlantPhysics, WithTheAddedTermsOffItIsThePapersModel) {
  const VehicleParams p = modelLikeCar();
  const double kappa = 0.05;
  State x{0.3, 0.05, 12.0, 0.4, 0.6, 0.08, 0.0};  // T = 0: no longitudinal tyre force
  const PlantState full = fullPlantDerivative(p, x, kappa);
  const State model = timeDerivative(p, x, Input{}, kappa);
  EXPECT_NEAR(full.x.n, model.n, 1e-12);
  EXPECT_NEAR(full.x.mu, model.mu, 1e-12);
  EXPECT_NEAR(full.x.vx, model.vx, 1e-9);
  EXPECT_NEAR(full.x.vy, model.vy, 1e-9);
  EXPECT_NEAR(full.x.r, model.r, 1e-9);
  EXPECT_NEAR(full.s, progressRate(x, kappa), 1e-12);
}

// A car on the grid: no tyre slips, a brake or rolling resistance does not push it backwards,
// and the throttle accelerates it with the motor force over the mass and the wheels' inertia.
TEST(FullPlantPhysics, AtStandstillOnlyTheThrottleMovesTheCar) {
  const VehicleParams p = defaultVehicle();
  for (const double T : {0.0, -1.0}) {
    const PlantState still = fullPlantDerivative(p, State{0.0, 0.0, 0.0, 0.0, 0.0, 0.3, T}, 0.1);
    EXPECT_EQ(still.s, 0.0) << "T = " << T;
    EXPECT_EQ(still.x.vx, 0.0) << "T = " << T;
    EXPECT_EQ(still.x.vy, 0.0) << "T = " << T;
    EXPECT_EQ(still.x.r, 0.0) << "T = " << T;
  }
  const FullPlantForces rest = fullPlantForces(p, State{0.0, 0.0, 0.0, 0.0, 0.0, 0.3, 0.5});
  EXPECT_EQ(rest.alpha_front, 0.0);  // the wheels do not move: no slip, however steered
  EXPECT_EQ(rest.alpha_rear, 0.0);
  // T = 0.2: 250 N per wheel, within the grip of the unloaded front wheels (about 630 N).
  const PlantState go = fullPlantDerivative(p, State{0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.2}, 0.0);
  EXPECT_NEAR(go.x.vx, 0.2 * p.motor_force / (p.mass + p.plant.equivalentWheelMass()), 1e-9);
}

// Above the standstill speed the slip angles are the model's, to the last bit.
TEST(FullPlantPhysics, RollingSlipAnglesAreTheModels) {
  const VehicleParams p = defaultVehicle();
  for (const double vx : {0.6, 3.0, 12.0}) {
    const State x{0.0, 0.0, vx, 0.3, 0.2, 0.05, 0.1};
    const FullPlantForces f = fullPlantForces(p, x);
    EXPECT_EQ(f.alpha_front, std::atan((x.vy + p.lf * x.r) / x.vx) - x.delta) << vx;
    EXPECT_EQ(f.alpha_rear, std::atan((x.vy - p.lr * x.r) / x.vx)) << vx;
  }
}

TEST(FullPlantPhysics, MagicFormulaWithoutEIsTheModelsTyreAndEChangesIt) {
  const VehicleParams p = defaultVehicle();
  const double alpha = -0.08;
  const ModelForces<double> f = modelForces(p, State{0, 0, 10, -0.8, 0, 0, 0});
  const double per_load = magicFormulaPerLoad(p.tire_front, 0.0, f.alpha_front);
  EXPECT_NEAR(per_load * p.normalLoadFront(), f.fy_front, 1e-9);
  // fssim's form D sin(C atan(B (1 - E) a + E atan(B a))) evaluated directly.
  const double b = p.tire_front.B, c = p.tire_front.C, d = p.tire_front.D, e = -0.58;
  const double fssim = d * std::sin(c * std::atan(b * (1 - e) * alpha + e * std::atan(b * alpha)));
  EXPECT_NEAR(magicFormulaPerLoad(p.tire_front, e, alpha), fssim, 1e-12);
  EXPECT_GT(std::abs(magicFormulaPerLoad(p.tire_front, e, alpha) -
                     magicFormulaPerLoad(p.tire_front, 0.0, alpha)),
            1e-3);
}

TEST(FullPlantPhysics, LoadTransferMovesMaTimesHOverLengthOrWidth) {
  const VehicleParams p = defaultVehicle();
  const WheelLoads still = wheelLoads(p, 0.0, 0.0, 0.0);
  EXPECT_NEAR(still.total(), p.mass * p.gravity, 1e-9);
  const double ax = 4.0, ay = 9.0;
  const WheelLoads accelerating = wheelLoads(p, 0.0, ax, 0.0);
  const double longitudinal = p.mass * ax * p.plant.cog_height / p.wheelbase();  // 130 N
  EXPECT_NEAR(still.front() - accelerating.front(), longitudinal, 1e-9);
  EXPECT_NEAR(accelerating.rear() - still.rear(), longitudinal, 1e-9);
  const WheelLoads cornering = wheelLoads(p, 0.0, 0.0, ay);  // left turn loads the right wheels
  // The roll-moment balance about the contact patches: (outer - inner) w/2 = m a_y h.
  const double moment = p.mass * ay * p.plant.cog_height;  // 448 N m
  const double outer = cornering.front_right + cornering.rear_right;
  const double inner = cornering.front_left + cornering.rear_left;
  EXPECT_NEAR((outer - inner) * 0.5 * p.plant.track_width, moment, 1e-9);
  EXPECT_NEAR(outer - inner, 2.0 * moment / p.plant.track_width, 1e-9);  // 747 N
  EXPECT_NEAR(cornering.total(), p.mass * p.gravity, 1e-9);
}

TEST(FullPlantPhysics, DownforceAddsCDownVSquaredSplitByTheBalance) {
  VehicleParams p = defaultVehicle();
  p.plant.aero_balance_front = 0.4;
  const double v = 20.0;
  const WheelLoads fast = wheelLoads(p, v, 0.0, 0.0);
  const WheelLoads still = wheelLoads(p, 0.0, 0.0, 0.0);
  const double downforce = 1.22 * 2.6 * 0.6 * v * v;  // car.yaml's C_Down: 761 N
  EXPECT_NEAR(fast.total() - still.total(), downforce, 1e-9);
  EXPECT_NEAR(fast.front() - still.front(), 0.4 * downforce, 1e-9);
}

// a_y of a car sliding straight (r = 0, delta = 0) with both axles at the Magic Formula peak:
// the whole grip D (m g + c_down v^2) acts sideways.
double peakLateralAcceleration(const VehicleParams& p, double v) {
  const TireParams& t = p.tire_front;
  // sin(C atan(u)) peaks at C atan(u) = -pi/2 (C < 0); solve u - E (u - atan u) = tan(pi/2/|C|).
  const double target = std::tan(0.5 * M_PI / std::abs(t.C));
  double u = target;
  for (int i = 0; i < 60; ++i) {
    const double g = u - p.plant.tire_E * (u - std::atan(u)) - target;
    const double dg = 1.0 - p.plant.tire_E * (1.0 - 1.0 / (1.0 + u * u));
    u -= g / dg;
  }
  const double alpha = u / t.B;  // the peak slip angle, ~0.15 rad
  State x{0.0, 0.0, v, -v * std::tan(alpha), 0.0, 0.0, 0.0};
  const FullPlantForces f = fullPlantForces(p, x);
  return f.ay;
}

TEST(FullPlantPhysics, DownforceRaisesTheGripByThePredictedRatio) {
  VehicleParams with = defaultVehicle();
  with.torque_vectoring_gain = 0.0;
  VehicleParams without = with;
  without.plant.downforce_coefficient = 0.0;
  const double v = 15.0;
  const double a_with = peakLateralAcceleration(with, v);
  const double a_without = peakLateralAcceleration(without, v);
  const double weight = with.mass * with.gravity;
  const double predicted = (weight + with.plant.downforce_coefficient * v * v) / weight;  // 1.23
  EXPECT_NEAR(a_with / a_without, predicted, 1e-6);
  // Without downforce the peak is D g (pure lateral: no tyre force is spent on F_x).
  EXPECT_NEAR(std::abs(a_without), with.tire_front.D * with.gravity, 1e-6);
}

TEST(FullPlantPhysics, CombinedSlipSaturatesOnTheFrictionEllipse) {
  const double load = 1000.0, mu = 1.6, fy0_per_load = -1.2;
  const TireForce pure = combinedSlipForce(load, mu, fy0_per_load, 0.0);
  EXPECT_NEAR(pure.fy, -1200.0, 1e-9);
  const TireForce driving = combinedSlipForce(load, mu, fy0_per_load, 0.6 * mu * load);
  EXPECT_NEAR(driving.fx, 960.0, 1e-9);
  EXPECT_NEAR(driving.fy, -1200.0 * 0.8, 1e-9);  // sqrt(1 - 0.6^2)
  const TireForce spinning = combinedSlipForce(load, mu, fy0_per_load, 5000.0);
  EXPECT_NEAR(spinning.fx, mu * load, 1e-9);
  EXPECT_NEAR(spinning.fy, 0.0, 1e-9);
  const TireForce lifted = combinedSlipForce(0.0, mu, fy0_per_load, 100.0);
  EXPECT_EQ(lifted.fx, 0.0);
  EXPECT_EQ(lifted.fy, 0.0);
}

TEST(FullPlantPhysics, ACoastingCarDeceleratesAtTheAnalyticRate) {
  // m_eff dv/dt = -(C_r0 + c_drag v^2), m_eff = m + n I_w / r^2 = 190 + 4 * 0.4 / 0.231^2:
  // v(t) = sqrt(a/b) tan(atan(v0 sqrt(b/a)) - sqrt(a b) t / m_eff).
  const VehicleParams p = defaultVehicle();
  const double a = p.rolling_resistance, b = p.plant.drag_coefficient;
  const double m_eff = p.mass + 4.0 * 0.4 / (0.231 * 0.231);
  EXPECT_NEAR(p.plant.equivalentWheelMass(), 29.98, 0.01);
  const Track& track = test::circleTrack();  // r = v_y = 0: kappa does not reach v_x
  PlantState state;
  state.x = {0.0, 0.0, 20.0, 0.0, 0.0, 0.0, 0.0};
  EXPECT_NEAR(fullPlantDerivative(p, state.x, 0.0).x.vx, -(a + b * 400.0) / m_eff, 1e-9);
  const double h = 0.0025, duration = 3.0;
  for (int k = 0; k < static_cast<int>(duration / h + 0.5); ++k) {
    state = rk4FullPlantStep(track, p, state, h);
  }
  const double v = std::sqrt(a / b) * std::tan(std::atan(20.0 * std::sqrt(b / a)) -
                                               std::sqrt(a * b) * duration / m_eff);
  EXPECT_NEAR(state.x.vx, v, 1e-6);
  EXPECT_NEAR(state.x.vy, 0.0, 1e-12);
}

TEST(FullPlantPhysics, TorqueVectoringComesFromTheWheelsAndIsTheRequestedMoment) {
  VehicleParams p = defaultVehicle();
  // Straight, no slip, steering to the left: the request p_tv (r_t - r) is far below the grip.
  const State x{0.0, 0.0, 10.0, 0.0, 0.0, 0.02, 0.0};
  const FullPlantForces f = fullPlantForces(p, x);
  const double requested = p.torque_vectoring_gain * std::tan(0.02) * 10.0 / p.wheelbase();
  EXPECT_NEAR(f.tv_moment, requested, 1e-9);
  EXPECT_NEAR(f.fx_tires, 0.0, 1e-9);  // a pure left/right split
}

}  // namespace
}  // namespace pitwall
