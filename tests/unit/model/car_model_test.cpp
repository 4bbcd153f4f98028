// The car model (ModelKind::Car, car_model.hpp) judged against code it does not share: the
// `full` plant's wheel loads and combined-slip tyre (solver/sim), the paper's model it must
// reduce to when the vehicle file's extra terms are zero, and the moment balance of a cornering
// car.
#include <array>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "solver/model/bicycle_model.hpp"
#include "solver/model/constraints.hpp"
#include "solver/model/magic_formula.hpp"
#include "solver/sim/combined_slip.hpp"
#include "solver/sim/wheel_loads.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall {
namespace {

// A state a racing car passes through: 5..20 m/s, moderate slip, |T| <= throttle.
State randomState(std::mt19937& rng, double throttle) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return {0.3 * u(rng), 0.2 * u(rng), 12.5 + 7.5 * u(rng), 0.4 * u(rng),
          0.8 * u(rng), 0.2 * u(rng), throttle * u(rng)};
}

// A car cornering near its steady state: the yaw rate within 10% of the kinematic one (the
// torque vectoring asks for little), little sideslip, |T| <= 0.1 (a quarter of F_M <= 125 N).
State nearSteadyState(std::mt19937& rng, const VehicleParams& p) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double vx = 12.5 + 7.5 * u(rng);
  const double delta = 0.2 * u(rng);
  const double r = vx * std::tan(delta) / p.wheelbase() * (1.0 + 0.1 * u(rng));
  return {0.3 * u(rng), 0.2 * u(rng), vx, 0.1 * u(rng), r, delta, 0.1 * u(rng)};
}

VehicleParams carVehicle() {
  return withModel(defaultVehicle(), ModelKind::Car);
}

// The axle loads are the full plant's (aero, its balance, m a_x h / L) at the chassis'
// acceleration the model itself gives. The model solves its loads (in closed form) with the
// front tyre's pure-slip force in the drag term, which the wheels' combined slip then reduces:
// near the steady state by < 4% of F_y,F, 60 N, which moves a_x by 60 sin(0.2) / m_eff
// < 0.06 m/s^2 and a load by k a_x < 2 N, k = m h / L = 32.5 kg. (Far from it, with a wheel
// near its ellipse, the loads are off by up to 1-2%: docs/vehicle.md "Models".)
TEST(CarModel, AxleLoadsAreTheFullPlantsAtTheModelsAcceleration) {
  const VehicleParams p = carVehicle();
  ASSERT_GT(p.plant.downforce_coefficient, 0.0);
  ASSERT_GT(p.plant.cog_height, 0.0);
  std::mt19937 rng(27);
  for (int trial = 0; trial < 200; ++trial) {
    const State x = nearSteadyState(rng, p);
    const ModelForces<double> f = modelForces(p, x);
    double ax = 0.0, ay = 0.0;
    bodyAccelerations(p, x, ax, ay);
    const WheelLoads plant = wheelLoads(p, x.vx, ax, 0.0);
    EXPECT_NEAR(f.load_front, plant.front(), 2.0) << "trial " << trial;
    EXPECT_NEAR(f.load_rear, plant.rear(), 2.0) << "trial " << trial;
    // Load transfer moves load, it does not make any: the total is weight and downforce.
    const double downforce = p.plant.downforce_coefficient * x.vx * x.vx;
    EXPECT_NEAR(f.load_front + f.load_rear, p.mass * p.gravity + downforce, 1e-9);
  }
}

// A car cornering at a_y: the moment of m a_y at the CoG height about the contact patches is
// balanced by the outer wheels' extra load, (F_z,outer - F_z,inner) w / 2 = m a_y h. The model's
// transfers are half that difference on each axle. Like the axle loads they are taken at the
// pure-slip forces, which near the steady state the combined slip reduces by < 4%.
TEST(CarModel, LateralTransferBalancesTheRollMoment) {
  const VehicleParams p = carVehicle();
  std::mt19937 rng(28);
  for (int trial = 0; trial < 100; ++trial) {
    const State x = nearSteadyState(rng, p);
    const ModelForces<double> f = modelForces(p, x);
    double ax = 0.0, ay = 0.0;
    bodyAccelerations(p, x, ax, ay);
    const double outer_minus_inner = 2.0 * (f.transfer_front + f.transfer_rear);
    const double moment = p.mass * ay * p.plant.cog_height;
    EXPECT_NEAR(outer_minus_inner * 0.5 * p.plant.track_width, moment,
                0.04 * std::abs(moment) + 1.0)
        << "trial " << trial;
    // Shared as the static loads (the full plant's equal roll-stiffness share).
    EXPECT_NEAR(f.transfer_front * p.lf, f.transfer_rear * p.lr, 1e-9);
  }
}

// Each axle's lateral force is the sum of its wheels' forces on the full plant's friction
// ellipse (combined_slip.cpp), each wheel on its own load with its motor's share and the Magic
// Formula with E. Inside the ellipse's smooth part (usage^2 <= 0.9) the two agree to roundoff.
TEST(CarModel, AxleLateralForceIsTheFullPlantsWheelsOnTheirOwnLoads) {
  const VehicleParams p = carVehicle();
  ASSERT_NE(p.plant.tire_E, 0.0);
  std::mt19937 rng(29);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const State x = randomState(rng, 0.3);
    const ModelForces<double> f = modelForces(p, x);
    const double mu_front = magicFormulaPerLoad(p.tire_front, p.plant.tire_E, f.alpha_front);
    const double mu_rear = magicFormulaPerLoad(p.tire_rear, p.plant.tire_E, f.alpha_rear);
    const std::array<double, 4> load = {
        0.5 * f.load_front - f.transfer_front, 0.5 * f.load_front + f.transfer_front,
        0.5 * f.load_rear - f.transfer_rear, 0.5 * f.load_rear + f.transfer_rear};
    const std::array<double, 4> drive = {f.drive_left, f.drive_right, f.drive_left, f.drive_right};
    const std::array<double, 4> grip = {p.tire_front.D, p.tire_front.D, p.tire_rear.D,
                                        p.tire_rear.D};
    bool smooth = true;
    for (int w = 0; w < 4; ++w) {
      const double used = drive[w] / (std::abs(grip[w]) * load[w]);
      smooth = smooth && load[w] > 0.0 && used * used <= 0.9;
    }
    if (!smooth) continue;
    ++checked;
    double front = 0.0, rear = 0.0;
    for (int w = 0; w < 2; ++w) front += combinedSlipForce(load[w], grip[w], mu_front, drive[w]).fy;
    for (int w = 2; w < 4; ++w) rear += combinedSlipForce(load[w], grip[w], mu_rear, drive[w]).fy;
    EXPECT_NEAR(f.fy_front, front, 1e-9 * std::max(1.0, std::abs(front))) << "trial " << trial;
    EXPECT_NEAR(f.fy_rear, rear, 1e-9 * std::max(1.0, std::abs(rear))) << "trial " << trial;
  }
  EXPECT_GT(checked, 200);
}

// With every term the paper leaves out set to nothing (no downforce, no CoG height, E = 0, no
// wheel inertia, the same drag, no torque vectoring, no motor force), the car model is the
// paper's: the same rates and each wheel's friction row its axle's.
TEST(CarModel, ReducesToThePapersModelWithoutTheFilesExtraTerms) {
  VehicleParams paper = defaultVehicle();
  paper.torque_vectoring_gain = 0.0;
  paper.plant.downforce_coefficient = 0.0;
  paper.plant.cog_height = 0.0;
  paper.plant.tire_E = 0.0;
  paper.plant.wheel_inertia = 0.0;
  paper.plant.drag_coefficient = paper.drag_coefficient;
  paper.plant.steering_rate_limit = 0.0;
  const VehicleParams car = withModel(paper, ModelKind::Car);
  ASSERT_EQ(car.rotating_mass, 0.0);
  std::mt19937 rng(30);
  for (int trial = 0; trial < 100; ++trial) {
    State x = randomState(rng, 0.0);
    const ModelState<double> a = timeDerivative(paper, x, Input{}, 0.05);
    const ModelState<double> b = timeDerivative(car, x, Input{}, 0.05);
    const auto ra = a.toArray();
    const auto rb = b.toArray();
    for (int i = 0; i < State::kSize; ++i) {
      EXPECT_NEAR(rb[i], ra[i], 1e-9 * std::max(1.0, std::abs(ra[i]))) << "rate " << i;
    }
    const auto axle = frictionEllipse(paper, modelForces(paper, x));
    const auto wheels = frictionRows(car, modelForces(car, x));
    for (int w = 0; w < 4; ++w) EXPECT_NEAR(wheels[w], axle[w / 2], 1e-9) << "wheel " << w;
  }
}

// CarFriction::PerAxle (MPC-Curv's prediction): the same loads, the pure-slip lateral force of
// each axle, and the paper's ellipse per axle on the car's axle load. It is a relaxation of the
// wheels' rows: an axle's usage (F_L + F_R) / (F_z,L + F_z,R) lies between its wheels' (both
// forces of one sign), so the axle's row is never above its worse wheel's.
TEST(CarModel, PerAxleFrictionIsThePapersEllipseOnTheCarsAxleLoads) {
  const VehicleParams wheel = carVehicle();
  VehicleParams axle = wheel;
  axle.car_friction = CarFriction::PerAxle;
  EXPECT_EQ(frictionRowCount(wheel), 4);
  EXPECT_EQ(frictionRowCount(axle), 2);
  std::mt19937 rng(31);
  int compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const State x = randomState(rng, 0.3);
    const ModelForces<double> fw = modelForces(wheel, x);
    const ModelForces<double> fa = modelForces(axle, x);
    EXPECT_NEAR(fa.load_front, fw.load_front, 1e-9 * fw.load_front) << "trial " << trial;
    EXPECT_NEAR(fa.load_rear, fw.load_rear, 1e-9 * fw.load_rear) << "trial " << trial;
    const double mu_front = magicFormulaPerLoad(axle.tire_front, axle.plant.tire_E, fa.alpha_front);
    const double mu_rear = magicFormulaPerLoad(axle.tire_rear, axle.plant.tire_E, fa.alpha_rear);
    EXPECT_NEAR(fa.fy_front, fa.load_front * mu_front, 1e-9 * fa.load_front) << "trial " << trial;
    EXPECT_NEAR(fa.fy_rear, fa.load_rear * mu_rear, 1e-9 * fa.load_rear) << "trial " << trial;

    const auto rows = frictionRows(axle, fa);
    const double half_force = axle.ellipse_long_weight * 0.5 * fa.motor_force;
    const double loads[2] = {fa.load_front, fa.load_rear};
    const double mus[2] = {mu_front, mu_rear};
    const double grips[2] = {axle.ellipse_scale * std::abs(axle.tire_front.D),
                             axle.ellipse_scale * std::abs(axle.tire_rear.D)};
    for (int i = 0; i < 2; ++i) {
      const double used = half_force / (grips[i] * loads[i]);
      const double lateral = mus[i] / grips[i];
      EXPECT_NEAR(rows[i], used * used + lateral * lateral, 1e-9) << "axle " << i;
    }
    EXPECT_EQ(rows[2], 0.0);
    EXPECT_EQ(rows[3], 0.0);

    const auto wheels = frictionRows(wheel, fw);
    const bool one_sign = fw.drive_left * fw.drive_right > 0.0;
    const bool loaded = 0.5 * fw.load_front > std::abs(fw.transfer_front) &&
                        0.5 * fw.load_rear > std::abs(fw.transfer_rear);
    if (!one_sign || !loaded) continue;
    ++compared;
    for (int i = 0; i < 2; ++i) {
      EXPECT_LE(rows[i], std::max(wheels[2 * i], wheels[2 * i + 1]) + 1e-12) << "axle " << i;
    }
  }
  EXPECT_GT(compared, 150);
}

// The wheels' inertia: a straight-line launch accelerates as F_x / (m + n I_w / r^2).
TEST(CarModel, WheelInertiaAddsItsEquivalentMassOnVx) {
  const VehicleParams p = carVehicle();
  ASSERT_GT(p.plant.equivalentWheelMass(), 0.0);
  const State x{0.0, 0.0, 10.0, 0.0, 0.0, 0.0, 0.5};
  const ModelForces<double> f = modelForces(p, x);
  const ModelState<double> d = timeDerivative(p, x, Input{}, 0.0);
  EXPECT_NEAR(d.vx, f.fx / (p.mass + p.plant.equivalentWheelMass()), 1e-12);
  EXPECT_LT(d.vx, f.fx / p.mass);
}

// The steering's lag as the model sees it: the wheels a lag tau behind the commanded ramp.
TEST(CarModel, ModelledLagPutsTheWheelsBehindTheCommandedRamp) {
  VehicleParams p = carVehicle();
  p.model_steering_lag = 0.03;
  const State x{0.0, 0.0, 10.0, 0.0, 0.0, 0.1, 0.2};
  const ModelForces<double> f = modelForces(p, x, Input{2.0, 0.0});
  EXPECT_NEAR(f.delta_wheel, 0.1 - 0.03 * 2.0, 1e-15);
  const ModelForces<double> held = modelForces(p, x, Input{0.0, 0.0});
  EXPECT_NEAR(held.delta_wheel, 0.1, 1e-15);
}

}  // namespace
}  // namespace pitwall
