#include "solver/identify/adaptive_closed_loop.hpp"

#include <gtest/gtest.h>

#include "solver/lto/lto_solver.hpp"
#include "solver/mpc/mpc_curv.hpp"
#include "tests/unit/mpc/fsg_fixture.hpp"

namespace pitwall {
namespace {

using test::fsg;

ClosedLoopOptions fullPlantLaps(const VehicleParams& plant, int laps) {
  ClosedLoopOptions o;
  o.mpc = withCarSettings(o.mpc);
  o.sim.plant = PlantKind::Full;
  o.sim.laps = laps;
  o.sim.max_time_s = 30.0 * laps;
  o.plant_vehicle = plant;
  return o;
}

// The plant carries 15% more mass than the vehicle file says (ballast the controller is not
// told of). Without adapting, lap 2 is as slow as lap 1; with --adapt's pipeline lap 2 runs on
// the line of the identified car and is close to the true car's LTO (the paper's model with the
// true mass), judged against an LTO the pipeline did not solve.
TEST(AdaptiveClosedLoop, MoreMassThanTheFileIsLearntOnLapOneAndLapTwoIsNearTheTrueCarsLto) {
  VehicleParams truth = fsg().vehicle;
  truth.mass *= 1.15;
  LtoOptions lto_options;
  lto_options.nodes = defaultLtoNodes(fsg().track, lto_options.scheme);
  const LtoResult true_lto = solveLto(fsg().track, truth, lto_options);
  ASSERT_TRUE(true_lto.solved()) << true_lto.message;

  const SimResult nominal =
      runClosedLoop(fsg().track, fsg().vehicle, fsg().line, fullPlantLaps(truth, 2));
  ASSERT_EQ(nominal.status, SimStatus::Completed) << nominal.message;
  const AdaptiveRun adaptive = runAdaptiveClosedLoop(fsg().track, fsg().vehicle, fsg().line,
                                                     fullPlantLaps(truth, 2), LtoOptions{});
  ASSERT_EQ(adaptive.combined.status, SimStatus::Completed) << adaptive.combined.message;
  ASSERT_EQ(adaptive.combined.lap_times_s.size(), 2u);
  ASSERT_TRUE(adaptive.identification.has_value());
  ASSERT_TRUE(adaptive.replanned && adaptive.replanned->solved());
  // Lap 1, the learning lap, is the nominal controller's below its believed grip.
  ClosedLoopOptions learning = fullPlantLaps(truth, 1);
  learning.mpc.grip_scale = kLearningGripScale;
  const SimResult learning_lap = runClosedLoop(fsg().track, fsg().vehicle, fsg().line, learning);
  ASSERT_EQ(learning_lap.status, SimStatus::Completed) << learning_lap.message;
  EXPECT_DOUBLE_EQ(adaptive.combined.lap_times_s[0], learning_lap.lap_times_s[0]);
  EXPECT_GT(adaptive.combined.lap_times_s[0], nominal.lap_times_s[0]);
  // The controller's paper model takes effective values: a mass above the file's (the ballast
  // and the wheels' inertia) and a grip above it too (the aero downforce the paper's model does
  // not have), so the new line is faster than the file's although the car is heavier.
  EXPECT_GT(adaptive.identification->vehicle.mass, 1.05 * fsg().vehicle.mass);
  const double adapted = adaptive.combined.lap_times_s[1];
  EXPECT_LT(adapted, 0.98 * nominal.lap_times_s[1]) << "adapting gained less than 2%";
  EXPECT_LT(adapted, 1.02 * true_lto.lap_time_s);
  EXPECT_LE(adaptive.combined.max_track_violation_m, 0.1);
  // One log over both runs, times continuing.
  ASSERT_GT(adaptive.combined.log.size(), adaptive.learning_laps.log.size());
  for (std::size_t k = 1; k < adaptive.combined.log.size(); ++k) {
    ASSERT_GT(adaptive.combined.log[k].time, adaptive.combined.log[k - 1].time) << "row " << k;
  }
}

// The car model at both levels, the plant with 10% less grip than the file: from rest, the
// learning lap (below the believed grip) stays on the track, which at the full belief it left,
// and the fit finds the plant's physical values (the car model's are not effective ones).
TEST(AdaptiveClosedLoop, CarModelLearnsLessGripOnASlowLapFromRestAndStaysOnTrack) {
  VehicleParams truth = fsg().vehicle;
  truth.tire_front.D *= 0.9;
  truth.tire_rear.D *= 0.9;
  LtoOptions lto_options;
  lto_options.model = ModelKind::Car;
  lto_options.nodes = defaultLtoNodes(fsg().track, lto_options.scheme);
  const LtoResult nominal_line = solveLto(fsg().track, fsg().vehicle, lto_options);
  ASSERT_TRUE(nominal_line.solved()) << nominal_line.message;
  ClosedLoopOptions o = fullPlantLaps(truth, 2);
  o.mpc.model = ModelKind::Car;
  o.flying_start = false;
  const AdaptiveRun run = runAdaptiveClosedLoop(fsg().track, fsg().vehicle,
                                                raceLineFromResult(nominal_line), o, LtoOptions{});
  ASSERT_EQ(run.combined.status, SimStatus::Completed) << run.combined.message;
  EXPECT_LE(run.combined.max_track_violation_m, SimOptions{}.off_track_tolerance_m);
  ASSERT_TRUE(run.identification.has_value());
  for (const IdentifiedParameter& p : run.identification->parameters) {
    if (p.key == "mass_kg") {
      EXPECT_NEAR(p.value, truth.mass, 0.05 * truth.mass);
    } else {
      EXPECT_NEAR(p.value, 1.44, 0.03 * 1.44) << p.key;
    }
  }
}

// A log that never determines the car (here: a fit asked for an impossible certainty): every lap
// is driven on the given line, the run completes, and it says what the log lacked.
TEST(AdaptiveClosedLoop, ALogThatNeverDeterminesTheCarLeavesEveryLapOnTheGivenLine) {
  ClosedLoopOptions o;
  o.sim.plant = PlantKind::Model;
  o.sim.laps = 2;
  o.sim.max_time_s = 60.0;
  IdentificationOptions strict;
  strict.max_relative_std_error = 1e-9;
  const AdaptiveRun run =
      runAdaptiveClosedLoop(fsg().track, fsg().vehicle, fsg().line, o, LtoOptions{}, {}, strict);
  ASSERT_EQ(run.combined.status, SimStatus::Completed) << run.combined.message;
  EXPECT_EQ(run.combined.lap_times_s.size(), 2u);
  EXPECT_EQ(run.learningLapCount(), 2);
  EXPECT_FALSE(run.identification.has_value());
  EXPECT_FALSE(run.replanned.has_value());
  EXPECT_NE(run.identification_error.find("does not determine"), std::string::npos)
      << run.identification_error;
  EXPECT_NE(run.combined.message.find("did not identify the car"), std::string::npos)
      << run.combined.message;
}

TEST(AdaptiveClosedLoop, OneLapIsNotEnoughToLearnAndDrive) {
  EXPECT_THROW(runAdaptiveClosedLoop(fsg().track, fsg().vehicle, fsg().line,
                                     fullPlantLaps(fsg().vehicle, 1), LtoOptions{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace pitwall
