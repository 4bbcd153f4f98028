// Closed-loop runs: lap timing, the end statuses, noise reproducibility, options.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "sim_test_support.hpp"
#include "solver/raceline/race_line.hpp"
#include "solver/sim/simulator.hpp"

namespace pitwall {
namespace {

SimOptions flyingFrom(const PlantState& state, int laps) {
  SimOptions options;
  options.start = StartMode::Flying;
  options.initial_state = carStateFromPlant(test::circleTrack(), state, 0.0);
  options.laps = laps;
  return options;
}

TEST(SimRun, LapTimeOnACircleAtKnownSpeed) {
  const Track& track = test::circleTrack();
  const VehicleParams p = defaultVehicle();
  const PlantState steady = test::steadyCornering(track, p, 8.0);
  test::ConstantInputController hold(Input{});
  const SimResult result = runSimulation(track, p, hold, flyingFrom(steady, 2));
  ASSERT_EQ(result.status, SimStatus::Completed) << result.message;
  ASSERT_EQ(result.lap_times_s.size(), 2u);
  // Speed along the centre line: sqrt(vx^2 + vy^2) at n = 0 with the car's side-slip.
  const double expected = track.length() / std::hypot(steady.x.vx, steady.x.vy);
  EXPECT_NEAR(result.lap_times_s[0], expected, 2e-3);
  EXPECT_NEAR(result.lap_times_s[1], expected, 2e-3);
  // The run stops in the substep that completes the second lap.
  EXPECT_NEAR(result.sim_time_s, 2.0 * expected, 0.0026);
  EXPECT_EQ(result.steps, static_cast<int>(result.log.size()));
  EXPECT_EQ(result.max_track_violation_m, 0.0);  // never near an edge
}

TEST(SimRun, RestStartTimesTheFirstLapFromZero) {
  const Track& track = test::circleTrack();
  const VehicleParams p = defaultVehicle();
  test::PurePursuitController driver(track, p, 8.0);
  SimOptions options;
  options.laps = 2;
  const SimResult result = runSimulation(track, p, driver, options);
  ASSERT_EQ(result.status, SimStatus::Completed) << result.message;
  ASSERT_EQ(result.lap_times_s.size(), 2u);
  EXPECT_EQ(result.log.front().vx, 0.0);  // from rest: standing on the line
  EXPECT_DOUBLE_EQ(result.log.front().s, 0.0);
  // The first crossing of the line ends lap 1, timed from t = 0: s wraps within one period of it.
  std::size_t wrap_row = 1;
  while (wrap_row < result.log.size() && result.log[wrap_row].s >= result.log[wrap_row - 1].s)
    ++wrap_row;
  ASSERT_LT(wrap_row, result.log.size());
  EXPECT_LE(result.lap_times_s[0], result.log[wrap_row].time);
  EXPECT_GE(result.lap_times_s[0], result.log[wrap_row - 1].time);
  EXPECT_NEAR(result.lap_times_s[1], track.length() / 8.0, 0.03 * track.length() / 8.0);
  EXPECT_NEAR(result.lap_times_s[0] + result.lap_times_s[1], result.sim_time_s, 0.0026);
}

TEST(SimRun, SteeringOutEndsOffTrackAndSaysWhere) {
  const Track& track = test::circleTrack();
  const VehicleParams p = defaultVehicle();
  const PlantState steady = test::steadyCornering(track, p, 8.0);
  test::ConstantInputController steer_left(Input{1.0, 0.0});  // tighter than the circle
  const SimResult result = runSimulation(track, p, steer_left, flyingFrom(steady, 1));
  ASSERT_EQ(result.status, SimStatus::OffTrack) << result.message;
  ASSERT_TRUE(result.off_track.has_value());
  EXPECT_TRUE(result.off_track->left);  // the inside of a counter-clockwise circle
  EXPECT_GT(result.off_track->violation_m, 0.1);
  EXPECT_LT(result.off_track->violation_m, 0.12);  // caught within one substep
  EXPECT_DOUBLE_EQ(result.max_track_violation_m, result.off_track->violation_m);
  const Eigen::Vector2d where(result.off_track->x, result.off_track->y);
  EXPECT_NEAR(track.project(where).s, result.off_track->s, 1e-6);
  EXPECT_NE(result.message.find("left edge"), std::string::npos) << result.message;
}

TEST(SimRun, RepeatedControllerFailuresEndAsSolverFailed) {
  const Track& track = test::circleTrack();
  const VehicleParams p = defaultVehicle();
  const PlantState steady = test::steadyCornering(track, p, 8.0);
  test::ConstantInputController always_failing(Input{}, 1000);
  const SimResult failed = runSimulation(track, p, always_failing, flyingFrom(steady, 1));
  EXPECT_EQ(failed.status, SimStatus::SolverFailed);
  EXPECT_EQ(failed.steps, 11);  // more than 10 consecutive failures
  EXPECT_NE(failed.message.find("11 consecutive"), std::string::npos) << failed.message;
  // Ten failures in a row are tolerated.
  test::ConstantInputController recovering(Input{}, 10);
  const SimResult recovered = runSimulation(track, p, recovering, flyingFrom(steady, 1));
  EXPECT_EQ(recovered.status, SimStatus::Completed) << recovered.message;
}

TEST(SimRun, NonFiniteCommandIsAFailedStepAndNeverReachesThePlant) {
  const Track& track = test::circleTrack();
  const VehicleParams p = defaultVehicle();
  const PlantState steady = test::steadyCornering(track, p, 8.0);
  test::ConstantInputController broken(Input{std::nan(""), 0.0});
  const SimResult result = runSimulation(track, p, broken, flyingFrom(steady, 1));
  EXPECT_EQ(result.status, SimStatus::SolverFailed);
  EXPECT_EQ(result.steps, 11);
  for (const SimLogRow& row : result.log) {
    EXPECT_TRUE(std::isfinite(row.n));
    EXPECT_EQ(row.steer_rate, 0.0);
  }
}

// A braked car comes to a standstill and stays there (the plant's low-speed branch: braking
// never reverses it); standing for stall_time_s ends the run.
TEST(SimRun, StoppedCarEndsAsSolverFailedAfterTheStallTime) {
  const Track& track = test::circleTrack();
  const VehicleParams p = defaultVehicle();
  for (const PlantKind plant : {PlantKind::Model, PlantKind::Full}) {
    SCOPED_TRACE(toString(plant));
    const PlantState slow = test::steadyCornering(track, p, 3.0);
    test::ConstantInputController brake(Input{0.0, -10.0});
    SimOptions options = flyingFrom(slow, 1);
    options.plant = plant;
    const SimResult result = runSimulation(track, p, brake, options);
    EXPECT_EQ(result.status, SimStatus::SolverFailed);
    EXPECT_NE(result.message.find("stood still"), std::string::npos) << result.message;
    // 3 m/s braked at about 25 m/s^2 stops within half a second; then 5 s of standing.
    EXPECT_GT(result.sim_time_s, options.stall_time_s);
    EXPECT_LT(result.sim_time_s, options.stall_time_s + 1.0);
    for (const SimLogRow& row : result.log) EXPECT_GE(row.vx, -1e-9);
    EXPECT_NEAR(result.log.back().vx, 0.0, 1e-9);
  }
}

// On the grid: both plants start at exactly v_x = 0 and stand still without a command.
TEST(SimRun, RestStartStandsStillWithoutThrottle) {
  const Track& track = test::circleTrack();
  const VehicleParams p = defaultVehicle();
  for (const PlantKind plant : {PlantKind::Model, PlantKind::Full}) {
    SCOPED_TRACE(toString(plant));
    test::ConstantInputController idle(Input{});
    SimOptions options;
    options.plant = plant;
    options.noise = {};
    options.max_time_s = 2.0;
    VehicleParams quiet = p;
    quiet.plant.position_noise = quiet.plant.heading_noise = 0.0;
    quiet.plant.speed_noise = quiet.plant.yaw_rate_noise = 0.0;
    const SimResult result = runSimulation(track, quiet, idle, options);
    EXPECT_EQ(result.status, SimStatus::TimeLimit) << result.message;
    ASSERT_FALSE(result.log.empty());
    for (const SimLogRow& row : result.log) {
      EXPECT_EQ(row.vx, 0.0);
      EXPECT_EQ(row.s, 0.0);
    }
  }
}

// The targets actuator takes the controller's set points: on the model plant the angle and the
// command reach them by the end of the period (within the rate boxes), whatever the rates say.
TEST(SimRun, TargetsActuatorReachesTheTargetsOnTheModelPlant) {
  const Track& track = test::circleTrack();
  const VehicleParams p = defaultVehicle();
  const PlantState steady = test::steadyCornering(track, p, 8.0);
  const double delta_target = steady.x.delta + 0.02;  // 0.8 rad/s over a period: inside the box
  test::TargetsController targets(delta_target, 0.6);
  SimOptions options = flyingFrom(steady, 1);
  options.actuator = ActuatorInput::Targets;
  options.max_time_s = 0.1;
  const SimResult result = runSimulation(track, p, targets, options);
  ASSERT_EQ(result.status, SimStatus::TimeLimit) << result.message;
  ASSERT_GE(targets.seen.size(), 2u);
  EXPECT_NEAR(targets.seen[1].delta, delta_target, 1e-9);
  // 0.6 is more than 10/s x 25 ms above T: the box limits each period's change to 0.25.
  EXPECT_NEAR(targets.seen[1].T, steady.x.T + 0.25, 1e-9);
  EXPECT_NEAR(targets.seen[2].T, steady.x.T + 0.5, 1e-9);
  EXPECT_NEAR(targets.seen[3].T, 0.6, 1e-9);
}

// On the full plant the set point reaches the steering motor one dead time late and is followed
// through the lag; the car reports the target it is given as T.
TEST(SimRun, TargetsActuatorOnTheFullPlantFollowsBehindDeadTimeAndLag) {
  const Track& track = test::circleTrack();
  VehicleParams p = defaultVehicle();
  p.plant.position_noise = p.plant.heading_noise = p.plant.speed_noise = 0.0;
  p.plant.yaw_rate_noise = 0.0;
  p.plant.estimation_latency = 0.0;
  const PlantState steady = test::steadyCornering(track, p, 8.0);
  test::TargetsController targets(steady.x.delta + 0.05, 0.3);
  SimOptions options = flyingFrom(steady, 1);
  options.plant = PlantKind::Full;
  options.actuator = ActuatorInput::Targets;
  options.max_time_s = 0.5;
  const SimResult result = runSimulation(track, p, targets, options);
  ASSERT_GE(result.log.size(), 10u);
  // One period (the 25 ms dead time): the wheels have not moved yet.
  EXPECT_NEAR(result.log[1].delta, steady.x.delta, 1e-12);
  // Then the 30 ms lag (and the 3 rad/s rate limit over its first 17 ms): close after 0.2 s.
  EXPECT_NEAR(result.log[9].delta, steady.x.delta + 0.05, 0.003);
  EXPECT_EQ(targets.seen[2].T, 0.3);
}

TEST(SimRun, TargetsActuatorNeedsAControllerThatGivesTargets) {
  const Track& track = test::circleTrack();
  const VehicleParams p = defaultVehicle();
  test::ConstantInputController rates_only(Input{});
  SimOptions options = flyingFrom(test::steadyCornering(track, p, 8.0), 1);
  options.actuator = ActuatorInput::Targets;
  const SimResult result = runSimulation(track, p, rates_only, options);
  EXPECT_EQ(result.status, SimStatus::SolverFailed);
  EXPECT_NE(result.message.find("no actuator targets"), std::string::npos) << result.message;
}

TEST(SimRun, MeasurementNoiseIsReproducibleWithAFixedSeed) {
  const Track& track = test::circleTrack();
  const VehicleParams p = defaultVehicle();
  SimOptions options;
  options.max_time_s = 2.0;
  options.noise.x = 0.05;
  options.noise.y = 0.05;
  options.noise.psi = 0.01;
  options.noise.vx = 0.1;
  options.seed = 7;
  const auto run = [&](std::uint32_t seed) {
    test::PurePursuitController driver(track, p, 8.0);
    SimOptions o = options;
    o.seed = seed;
    const SimResult result = runSimulation(track, p, driver, o);
    return std::make_pair(result, driver.seen);
  };
  const auto [first, seen_first] = run(7);
  const auto [again, seen_again] = run(7);
  const auto [other, seen_other] = run(8);
  EXPECT_EQ(first.status, SimStatus::TimeLimit);
  ASSERT_EQ(seen_first.size(), seen_again.size());
  ASSERT_EQ(first.log.size(), again.log.size());
  for (std::size_t i = 0; i < seen_first.size(); ++i) {
    EXPECT_EQ(seen_first[i].x, seen_again[i].x);
    EXPECT_EQ(seen_first[i].vx, seen_again[i].vx);
    EXPECT_EQ(first.log[i].n, again.log[i].n);
  }
  EXPECT_NE(seen_first[5].x, seen_other[5].x);
  // The controller saw noise, the log kept the truth.
  EXPECT_NE(seen_first[5].x, first.log[5].x);
  EXPECT_NEAR(seen_first[5].x, first.log[5].x, 0.5);
  // Fields without noise are passed through unchanged.
  EXPECT_EQ(seen_first[5].r, first.log[5].r);
}

TEST(SimRun, TimeLimitAndCancellation) {
  const Track& track = test::circleTrack();
  const VehicleParams p = defaultVehicle();
  test::PurePursuitController driver(track, p, 8.0);
  SimOptions options;
  options.max_time_s = 1.0;
  const SimResult limited = runSimulation(track, p, driver, options);
  EXPECT_EQ(limited.status, SimStatus::TimeLimit);
  EXPECT_EQ(limited.steps, 40);
  EXPECT_NEAR(limited.sim_time_s, 1.0, 1e-9);

  options.max_time_s = 10.0;
  int calls = 0;
  const SimResult cancelled = runSimulation(track, p, driver, options, [&](const SimProgress& pr) {
    ++calls;
    EXPECT_GE(pr.sim_time_s, 1.0 - 1e-9);
    return false;
  });
  EXPECT_EQ(cancelled.status, SimStatus::Cancelled);
  EXPECT_EQ(calls, 1);
  EXPECT_NEAR(cancelled.sim_time_s, 1.0, 1e-9);

  int reports = 0;
  options.max_time_s = 3.0;
  runSimulation(track, p, driver, options, [&](const SimProgress&) { return ++reports > 0; });
  EXPECT_EQ(reports, 3);  // at t = 1, 2 and 3 s; the limit ends the run before step 121
}

TEST(SimRun, PlantMismatchChangesTheRunNotTheController) {
  const Track& track = test::circleTrack();
  const VehicleParams nominal = defaultVehicle();
  VehicleParams heavy = nominal;
  heavy.mass *= 1.3;
  SimOptions options;
  options.laps = 1;
  test::PurePursuitController a(track, nominal, 8.0), b(track, nominal, 8.0);
  const SimResult light_run = runSimulation(track, nominal, a, options);
  const SimResult heavy_run = runSimulation(track, heavy, b, options);
  ASSERT_EQ(light_run.status, SimStatus::Completed) << light_run.message;
  ASSERT_EQ(heavy_run.status, SimStatus::Completed) << heavy_run.message;
  EXPECT_GT(heavy_run.lap_times_s[0], light_run.lap_times_s[0]);  // slower to accelerate
}

// A race line round the 30 m circle at a constant speed vx that says it accelerates at ax.
RaceLine circleLine(double vx, double ax) {
  RaceLine line;
  for (int i = 0; i < 20; ++i) {
    const double a = 2.0 * M_PI * i / 20.0;
    line.s.push_back(30.0 * a);
    line.x.push_back(30.0 * std::cos(a));
    line.y.push_back(30.0 * std::sin(a));
    line.psi.push_back(a + 0.5 * M_PI);
    line.kappa.push_back(1.0 / 30.0);
    line.vx.push_back(vx);
    line.ax.push_back(ax);
  }
  line.length_m = 60.0 * M_PI;
  return line;
}

TEST(SimRun, FlyingStartFromARaceLine) {
  const RaceLine line = circleLine(8.0, 0.0);
  const VehicleParams p = defaultVehicle();
  const CarState car = flyingStart(line, p);
  EXPECT_DOUBLE_EQ(car.x, 30.0);
  EXPECT_DOUBLE_EQ(car.psi, 0.5 * M_PI);
  EXPECT_DOUBLE_EQ(car.vx, 8.0);
  EXPECT_NEAR(car.r, 8.0 / 30.0, 1e-12);
  EXPECT_NEAR(car.delta, std::atan(p.wheelbase() / 30.0), 1e-12);
  EXPECT_GT(car.T, 0.0);
  // Driven with the pure pursuit, the flying lap starts on the line and completes.
  test::PurePursuitController driver(test::circleTrack(), p, 8.0);
  SimOptions options;
  options.start = StartMode::Flying;
  options.initial_state = car;
  const SimResult result = runSimulation(test::circleTrack(), p, driver, options);
  ASSERT_EQ(result.status, SimStatus::Completed) << result.message;
  EXPECT_NEAR(result.lap_times_s[0], test::circleTrack().length() / 8.0, 0.5);
}

// A flying start in a braking zone (track_5's cone map starts in one, at -9.3 m/s^2) must not
// arrive at the line's first corner at cruise throttle: the car is put on the line with the
// command that gives the line's acceleration there.
TEST(SimRun, FlyingStartCommandsTheLinesAcceleration) {
  const VehicleParams p = defaultVehicle();
  // The paper's model plant, and the car model's, whose v_x also spins up the wheels (30 kg on
  // the default car, as on the `full` plant): the command is the bare mass's, so that car gets
  // m / (m + m_w) of the line's acceleration.
  for (const ModelKind model : {ModelKind::Paper, ModelKind::Car}) {
    const double share =
        model == ModelKind::Car ? p.mass / (p.mass + p.plant.equivalentWheelMass()) : 1.0;
    for (const double ax : {-6.0, 0.0, 3.0}) {
      SCOPED_TRACE(std::string(toString(model)) + ", line a_x " + std::to_string(ax));
      SimOptions options;
      options.model = model;
      options.start = StartMode::Flying;
      const CarState car = flyingStart(circleLine(12.0, ax), p, longitudinalModelOf(options));
      // Held (zero rates) for 0.2 s, the car accelerates as the line does.
      test::ConstantInputController hold(Input{});
      options.initial_state = car;
      options.max_time_s = 0.2;
      runSimulation(test::circleTrack(), p, hold, options);
      ASSERT_GE(hold.seen.size(), 8u);
      const double elapsed = options.control_period_s * static_cast<double>(hold.seen.size() - 1);
      const double measured = (hold.seen.back().vx - hold.seen.front().vx) / elapsed;
      EXPECT_NEAR(measured, share * ax, 0.3) << "command T " << car.T;
      if (ax < 0.0) {
        EXPECT_LT(car.T, 0.0);
      }
    }
  }
  // The `full` plant moves v_x by the car's equations, the model plant by the model's.
  SimOptions full;
  full.plant = PlantKind::Full;
  EXPECT_EQ(longitudinalModelOf(full), ModelKind::Car);
  // A line whose a_x is not a number gives no start.
  RaceLine bad = circleLine(12.0, 0.0);
  bad.ax[0] = std::nan("");
  EXPECT_THROW(flyingStart(bad, p), std::invalid_argument);
}

TEST(SimRun, BadOptionsAreRejected) {
  const VehicleParams p = defaultVehicle();
  test::ConstantInputController hold(Input{});
  SimOptions flying;
  flying.start = StartMode::Flying;
  EXPECT_THROW(runSimulation(test::circleTrack(), p, hold, flying), std::invalid_argument);
  SimOptions no_substeps;
  no_substeps.substeps = 0;
  EXPECT_THROW(runSimulation(test::circleTrack(), p, hold, no_substeps), std::invalid_argument);
}

}  // namespace
}  // namespace pitwall
