// MPC-Curv against the plant it controls: its one-step prediction is what the plant does, its
// commands respect the input boxes, and a QP it cannot solve gives the safe fallback.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "solver/lto/lto_solver.hpp"
#include "solver/mpc/mpc_curv.hpp"
#include "solver/raceline/race_line.hpp"
#include "solver/raceline/reference_path.hpp"
#include "solver/sim/plant.hpp"
#include "solver/sim/simulator.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "tests/unit/mpc/fsg_fixture.hpp"

namespace pitwall {
namespace {

using test::fsg;
using test::FsgSetup;

PlantState onRaceLine(const LtoResult& lto, int node) {
  const RaceLinePoint& p = lto.points[node];
  PlantState ps;
  ps.s = p.s;
  ps.x = State{p.n, p.mu, p.vx, p.vy, p.r, p.delta, p.T};
  return ps;
}

TEST(MpcCurv, OneStepPredictionIsWhatThePlantDoes) {
  const FsgSetup& f = fsg();
  ASSERT_TRUE(f.lto.solved());
  const ReferencePath ref = ReferencePath::fromRaceLine(f.line, f.track);
  MpcCurv mpc(f.vehicle, ref, MpcOptions{});
  PlantState ps = onRaceLine(f.lto, 0);
  double t = 0.0;
  for (int step = 0; step < 40; ++step) {
    const ControlOutput out = mpc.control(carStateFromPlant(f.track, ps, t));
    ASSERT_TRUE(out.ok) << "step " << step;
    const State predicted = mpc.predictedStates()[1];
    ps = stepPlant(f.track, f.vehicle, ps, out.u, 0.025, 10);
    t += 0.025;
    double s = 0.0;
    const State actual = mpc.toPathState(carStateFromPlant(f.track, ps, t), s);
    // The QP's x_1 is the RK4 step linearised at the previous plan's input, so it differs from
    // the plant (10 RK4 substeps, kappa following s) by the linearisation error in the input
    // change: millimetres, and 0.1% of the speed (a wrong Jacobian is off by far more).
    EXPECT_NEAR(predicted.n, actual.n, 5e-3) << "step " << step;
    EXPECT_NEAR(predicted.mu, actual.mu, 5e-3) << "step " << step;
    EXPECT_NEAR(predicted.vx, actual.vx, 1e-3 * actual.vx) << "step " << step;
    EXPECT_NEAR(predicted.delta, actual.delta, 1e-9) << "step " << step;
    EXPECT_NEAR(predicted.T, actual.T, 1e-9) << "step " << step;
  }
}

TEST(MpcCurv, CommandsStayInsideTheInputBoxes) {
  const FsgSetup& f = fsg();
  const ReferencePath ref = ReferencePath::fromCenterline(f.track, f.line);
  MpcCurv mpc(f.vehicle, ref, MpcOptions{});
  PlantState ps;
  ps.x = State{0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0};
  double t = 0.0;
  double first_vx = ps.x.vx;
  for (int step = 0; step < 40; ++step) {
    const ControlOutput out = mpc.control(carStateFromPlant(f.track, ps, t));
    EXPECT_TRUE(out.ok);
    EXPECT_LE(std::abs(out.u.steer_rate), f.vehicle.steering_rate_max + 1e-9);
    EXPECT_LE(std::abs(out.u.throttle_rate), f.vehicle.throttle_rate_max + 1e-9);
    EXPECT_GT(out.solve_time_s, 0.0);
    EXPECT_GT(out.iterations, 0);
    ps = stepPlant(f.track, f.vehicle, ps, out.u, 0.025, 10);
    t += 0.025;
  }
  // Maximising progress on FSG's start straight means accelerating.
  EXPECT_GT(ps.x.vx, first_vx + 3.0);
}

TEST(MpcCurv, UnsolvableQpGivesTheBrakingFallback) {
  const FsgSetup& f = fsg();
  const ReferencePath ref = ReferencePath::fromCenterline(f.track, f.line);
  MpcOptions o;
  o.qp.max_iterations = 1;  // the interior point cannot converge in one step
  MpcCurv mpc(f.vehicle, ref, o);
  PlantState ps;
  ps.x = State{0.0, 0.0, 10.0, 0.0, 0.0, 0.1, 0.3};
  const ControlOutput out = mpc.control(carStateFromPlant(f.track, ps, 0.0));
  EXPECT_FALSE(out.ok);
  // No plan yet: steer back to centre and brake, at the maximum rates.
  EXPECT_LT(out.u.steer_rate, 0.0);
  EXPECT_DOUBLE_EQ(out.u.throttle_rate, -f.vehicle.throttle_rate_max);
}

// The targets are the controller's integrated command, the plan's stage-1 steering angle and
// driver command: they advance by dt x rate from the previous targets whatever the car reports.
// A steering that lags (here: one that does not move at all) must not drag them back, which is
// what a target built as measured + dt x rate did (issue 26).
TEST(MpcCurv, TargetsAreTheIntegratedCommandNotTheMeasurementPlusARate) {
  const FsgSetup& f = fsg();
  const ReferencePath ref = ReferencePath::fromRaceLine(f.line, f.track);
  MpcCurv mpc(f.vehicle, ref, MpcOptions{});
  PlantState ps = onRaceLine(f.lto, 0);
  const double stuck_delta = ps.x.delta;
  double t = 0.0;
  double delta_target = ps.x.delta;
  double T_target = ps.x.T;
  bool moved = false;
  for (int step = 0; step < 40; ++step) {
    CarState state = carStateFromPlant(f.track, ps, t);
    state.delta = stuck_delta;  // the wheels never follow
    const ControlOutput out = mpc.control(state);
    ASSERT_TRUE(out.ok) << "step " << step;
    ASSERT_TRUE(out.has_targets);
    const double dt = mpc.options().dt;
    EXPECT_NEAR(out.delta_target, delta_target + dt * out.u.steer_rate, 1e-12) << step;
    EXPECT_NEAR(out.T_target, T_target + dt * out.u.throttle_rate, 1e-12) << step;
    // The plan's stage 1 is where its rates take the command.
    EXPECT_NEAR(mpc.predictedStates()[1].delta, out.delta_target, 1e-9) << step;
    EXPECT_NEAR(mpc.predictedStates()[1].T, out.T_target, 1e-9) << step;
    delta_target = out.delta_target;
    T_target = out.T_target;
    moved = moved || std::abs(out.delta_target - stuck_delta) > 0.02;
    ps = stepPlant(f.track, f.vehicle, ps, out.u, dt, 10);
    t += dt;
  }
  EXPECT_TRUE(moved);  // the command leads the stuck wheel
  // After a reset the command starts again from what the car reports.
  mpc.reset();
  CarState state = carStateFromPlant(f.track, ps, t);
  const ControlOutput out = mpc.control(state);
  EXPECT_NEAR(out.delta_target, state.delta + mpc.options().dt * out.u.steer_rate, 1e-12);
}

// A car on the grid: v_x = 0 made every QP fail before the low-speed branch (the slip angles
// divide by v_x, and v_x >= v_x,min = 1 m/s was a hard bound at stage 1). Now it drives off,
// from a cold start without a prepared plan too (the car settings' first plan, cut to the
// step's budget, had a tail braking to a standstill until the cold start went on in the next
// steps: 5.9 m/s after 2 s instead of 16).
TEST(MpcCurv, FromAStandstillTheControllerDrivesOff) {
  const FsgSetup& f = fsg();
  const ReferencePath ref = ReferencePath::fromRaceLine(f.line, f.track);
  for (const bool car_settings : {false, true}) {
    SCOPED_TRACE(car_settings ? "car settings" : "paper settings");
    MpcCurv mpc(f.vehicle, ref, car_settings ? withCarSettings(MpcOptions{}) : MpcOptions{});
    PlantState ps;  // at rest on the start line
    double t = 0.0;
    int ok = 0;
    for (int step = 0; step < 80; ++step) {
      const ControlOutput out = mpc.control(carStateFromPlant(f.track, ps, t));
      ok += out.ok ? 1 : 0;
      EXPECT_TRUE(std::isfinite(out.u.steer_rate) && std::isfinite(out.u.throttle_rate));
      ps = stepPlant(f.track, f.vehicle, ps, out.u, 0.025, 10);
      t += 0.025;
    }
    EXPECT_EQ(ok, 80);
    // 2 s from rest at about half the grip: well past the low-speed branch.
    EXPECT_GT(ps.x.vx, 8.0);
  }
}

// prepare() builds the first plan at start-up, so the first reply is a warm step within the
// normal cap; without it (or for a state far from the prepared one) the first reply is a cold
// start, bounded by the recovery cap. Either way no first reply does the uncapped cold start.
TEST(MpcCurv, FirstReplyIsBoundedWithOrWithoutAPreparedPlan) {
  const FsgSetup& f = fsg();
  const ReferencePath ref = ReferencePath::fromRaceLine(f.line, f.track);
  const MpcOptions options = withCarSettings(MpcOptions{});
  const CarState grid = carStateFromPlant(f.track, PlantState{}, 0.0);
  {
    MpcCurv mpc(f.vehicle, ref, options);
    mpc.prepare(grid);
    const ControlOutput out = mpc.control(grid);
    EXPECT_TRUE(out.ok);
    EXPECT_LE(out.iterations, options.qp_iterations_per_step);
  }
  for (const bool prepared : {false, true}) {
    MpcCurv mpc(f.vehicle, ref, options);
    if (prepared) mpc.prepare(grid);  // for the grid, but the car arrives flying
    const ControlOutput out = mpc.control(flyingStart(f.line, f.vehicle));
    EXPECT_TRUE(out.ok) << prepared;
    EXPECT_GT(out.iterations, 0);
    EXPECT_LE(out.iterations, options.recovery_qp_iterations_per_step) << prepared;
  }
  // Prepared for the grid, the car shows up 100 m down the line: it is found there (the whole
  // path is searched, not the prepared plan's neighbourhood) and started cold.
  MpcCurv mpc(f.vehicle, ref, options);
  mpc.prepare(grid);
  const PlantState far = onRaceLine(f.lto, static_cast<int>(f.lto.points.size() / 3));
  const CarState state = carStateFromPlant(f.track, far, 0.0);
  const ControlOutput out = mpc.control(state);
  EXPECT_TRUE(out.ok);
  EXPECT_LE(out.iterations, options.recovery_qp_iterations_per_step);
  // s_reference is the plan's start, the state rolled through the two steps of delay (0.4 m).
  const Track::Frenet truth = ref.path().project({state.x, state.y});
  EXPECT_NEAR(out.s_reference, truth.s, 1.0);
}

// The speed row of every stage but the first and the last along 4 s of a flying FSG lap, where
// the first hairpin is braked for: below 0.98 of the profile where it falls at more than
// 0.5 m/s^2 over the next 5 m, the car's v_x,max elsewhere (MpcOptions::braking_speed_factor); with
// the paper's model, v_x,max at every such stage. In a braking zone the bound is never below
// the speed braking from the measured one at the reach reaches (braking_reach_share of ellipse
// scale x min|D| x g). Both kinds of stage must occur, or the test saw no braking zone. The
// start is `overspeed` faster than the line; returns how many stages the reach set.
int expectBrakingZoneBounds(ModelKind model, std::optional<double> factor, double expected,
                            double reach_share = MpcOptions{}.braking_reach_share,
                            double overspeed = 0.0) {
  const FsgSetup& f = fsg();
  const ReferencePath ref = ReferencePath::fromRaceLine(f.line, f.track);
  MpcOptions options;
  options.model = model;
  options.braking_speed_factor = factor;
  options.braking_reach_share = reach_share;
  const double reach = reach_share * f.vehicle.ellipse_scale *
                       std::min(std::abs(f.vehicle.tire_front.D), std::abs(f.vehicle.tire_rear.D)) *
                       f.vehicle.gravity;
  MpcCurv mpc(f.vehicle, ref, options);
  CarState start = flyingStart(f.line, f.vehicle);
  start.vx += overspeed;
  PlantState ps = plantFromCarState(f.track, start);
  int braking = 0;
  int free = 0;
  int reached = 0;
  for (int step = 0; step < 160; ++step) {
    const double t = 0.025 * step;
    const ControlOutput out = mpc.control(carStateFromPlant(f.track, ps, t));
    const auto& qp = mpc.lastQp();
    const std::vector<double>& s = mpc.lastQpProgress();
    const double v0 = qp.x0(State::kVx);
    for (int k = 1; k < options.horizon; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      const double profile = ref.speedLimit(s[uk]);
      const double ahead = ref.speedLimit(s[uk] + options.braking_lookahead_m);
      const bool falls = (profile * profile - ahead * ahead) / (2.0 * options.braking_lookahead_m) >
                         options.braking_deceleration_mps2;
      const double bound = qp.stages[uk].ubx[2];  // the v_x row of the state box
      (falls ? braking : free) += 1;
      double want = f.vehicle.vx_max;
      if (falls && expected > 0.0) {
        const double reachable = reach > 0.0 ? v0 - reach * k * options.dt : 0.0;
        if (reachable > expected * profile && reachable < f.vehicle.vx_max) ++reached;
        want = std::min(f.vehicle.vx_max, std::max(expected * profile, reachable));
      }
      EXPECT_DOUBLE_EQ(bound, want) << "step " << step << " stage " << k << " s " << s[uk];
    }
    ps = stepPlant(f.track, f.vehicle, ps, out.u, 0.025, 10);
  }
  EXPECT_GT(braking, 100);
  EXPECT_GT(free, 100);
  return reached;
}

TEST(MpcCurv, WithTheCarModelEveryStageOfABrakingZoneKeepsBelowTheProfile) {
  expectBrakingZoneBounds(ModelKind::Car, std::nullopt, 0.98);
}

TEST(MpcCurv, TheBrakingZoneBoundIsOffWithThePapersModelAndCanBeSetForEither) {
  expectBrakingZoneBounds(ModelKind::Paper, std::nullopt, 0.0);
  expectBrakingZoneBounds(ModelKind::Paper, 1.0, 1.0);
  expectBrakingZoneBounds(ModelKind::Car, 0.0, 0.0);
}

// A car 4 m/s faster than the line into FSG's first hairpin: the profile's bound at the first
// stages is more than it can brake off, so there the reach sets them; with the share at 0 the
// profile alone sets every one.
TEST(MpcCurv, ABrakingZoneNeverAsksForMoreDecelerationThanTheReach) {
  EXPECT_GT(expectBrakingZoneBounds(ModelKind::Car, std::nullopt, 0.98,
                                    MpcOptions{}.braking_reach_share, 4.0),
            20);
  expectBrakingZoneBounds(ModelKind::Car, std::nullopt, 0.98, 0.0, 4.0);
}

TEST(MpcCurv, PlansInTheVehiclesCorridorUnlessToldOtherwise) {
  const FsgSetup& f = fsg();
  const ReferencePath ref = ReferencePath::fromRaceLine(f.line, f.track);
  VehicleParams v = f.vehicle;
  v.edge_margin = 0.25;
  EXPECT_EQ(MpcCurv(v, ref, MpcOptions{}).trackMargin(), 0.25);
  MpcOptions o;
  o.track_margin_m = 0.05;
  EXPECT_EQ(MpcCurv(v, ref, o).trackMargin(), 0.05);
}

}  // namespace
}  // namespace pitwall
