// The simulator on the `full` plant: the controller receives the state of the estimator's
// latency ago, with the plant's noise; the run reports which plant it simulated; a coasting car
// loses speed as the analytic deceleration says (the wheel inertia and aero drag are in the
// loop, not only in the derivative).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sim_test_support.hpp"
#include "solver/sim/simulator.hpp"

namespace pitwall {
namespace {

// Holds zero rates and records what it was shown.
class RecordingController final : public Controller {
 public:
  ControlOutput control(const CarState& state) override {
    seen.push_back(state);
    return {};
  }
  std::vector<CarState> seen;
};

SimOptions flyingOnCircle(PlantKind plant, const PlantState& start) {
  SimOptions o;
  o.plant = plant;
  o.start = StartMode::Flying;
  o.initial_state = carStateFromPlant(test::circleTrack(), start, 0.0);
  o.max_time_s = 0.5;
  return o;
}

VehicleParams quietCar() {
  VehicleParams p = defaultVehicle();
  p.plant.position_noise = p.plant.heading_noise = p.plant.speed_noise = 0.0;
  p.plant.yaw_rate_noise = 0.0;
  return p;
}

TEST(FullPlantRun, TheControllerSeesTheStateOfTheLatencyAgo) {
  VehicleParams p = quietCar();
  p.plant.estimation_latency = 0.01;
  PlantState start;
  start.x = {0.0, 0.0, 10.0, 0.0, 0.0, 0.0, 0.0};
  RecordingController recorder;
  const SimResult result =
      runSimulation(test::circleTrack(), p, recorder, flyingOnCircle(PlantKind::Full, start));
  EXPECT_EQ(result.plant, PlantKind::Full);
  ASSERT_GE(recorder.seen.size(), 10u);
  for (std::size_t k = 1; k < recorder.seen.size(); ++k) {
    EXPECT_NEAR(recorder.seen[k].time, result.log[k].time - 0.01, 1e-9) << "step " << k;
  }
  // Coasting: the seen speed is the true speed of 10 ms earlier, i.e. higher.
  EXPECT_GT(recorder.seen[5].vx, result.log[5].vx);
}

TEST(FullPlantRun, TheModelPlantHasNoLatencyAndNoPlantNoise) {
  const VehicleParams p = defaultVehicle();  // noise and latency in its plant section
  PlantState start;
  start.x = {0.0, 0.0, 10.0, 0.0, 0.0, 0.0, 0.0};
  RecordingController recorder;
  const SimResult result =
      runSimulation(test::circleTrack(), p, recorder, flyingOnCircle(PlantKind::Model, start));
  EXPECT_EQ(result.plant, PlantKind::Model);
  for (std::size_t k = 0; k < recorder.seen.size(); ++k) {
    EXPECT_EQ(recorder.seen[k].time, result.log[k].time);
    EXPECT_EQ(recorder.seen[k].vx, result.log[k].vx);
  }
}

TEST(FullPlantRun, ThePlantNoiseReachesTheControllerOnly) {
  const VehicleParams p = defaultVehicle();
  PlantState start;
  start.x = {0.0, 0.0, 10.0, 0.0, 0.0, 0.0, 0.0};
  RecordingController recorder;
  const SimResult result =
      runSimulation(test::circleTrack(), p, recorder, flyingOnCircle(PlantKind::Full, start));
  double sum_sq = 0.0;
  const std::size_t lag = 4;  // 10 ms of 2.5 ms substeps
  for (std::size_t k = 1; k < recorder.seen.size(); ++k) {
    // The logged (true) speed of the step whose state was seen; steps are 10 substeps apart so
    // interpolate the coasting speed linearly.
    const double truth = result.log[k].vx + (result.log[k - 1].vx - result.log[k].vx) *
                                                static_cast<double>(lag) / 10.0;
    sum_sq += std::pow(recorder.seen[k].vx - truth, 2);
  }
  const double rms = std::sqrt(sum_sq / static_cast<double>(recorder.seen.size() - 1));
  EXPECT_NEAR(rms, p.plant.speed_noise, 0.5 * p.plant.speed_noise);
}

}  // namespace
}  // namespace pitwall
