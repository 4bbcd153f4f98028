#include "solver/identify/vehicle_identification.hpp"

#include <map>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "solver/identify/motion_samples.hpp"
#include "solver/mpc/closed_loop.hpp"
#include "solver/mpc/mpc_curv.hpp"
#include "tests/unit/mpc/fsg_fixture.hpp"

namespace pitwall {
namespace {

using test::fsg;

// A flying lap of FSG on the `full` plant (per-wheel loads and combined slip, aero, the Magic
// Formula with E, wheel inertia, actuator lags), driven by MPC-Curv with the nominal car on the
// nominal line: the controller is not told of `plant`'s difference. The plant's equations are
// not the identification's model, so this judges it against a car it does not describe exactly.
SimResult driveLap(const VehicleParams& plant) {
  ClosedLoopOptions o;
  o.mpc = withCarSettings(o.mpc);
  o.sim.plant = PlantKind::Full;
  o.sim.laps = 1;
  o.sim.max_time_s = 40.0;
  o.plant_vehicle = plant;
  return runClosedLoop(fsg().track, fsg().vehicle, fsg().line, o);
}

// Each plant's lap is driven once per process (the noisy log is the clean lap's with noise).
const SimResult& lapOnTheFullPlant(const std::string& name, const VehicleParams& plant) {
  static std::map<std::string, SimResult> laps;
  auto it = laps.find(name);
  if (it == laps.end()) it = laps.emplace(name, driveLap(plant)).first;
  return it->second;
}

const IdentifiedParameter& parameter(const VehicleIdentification& id, const std::string& key) {
  for (const IdentifiedParameter& p : id.parameters) {
    if (p.key == key) return p;
  }
  throw std::out_of_range(key);
}

void expectIdentifies(const VehicleParams& truth, const VehicleIdentification& id) {
  const IdentifiedParameter& front = parameter(id, "tire_front.D");
  const IdentifiedParameter& rear = parameter(id, "tire_rear.D");
  const IdentifiedParameter& mass = parameter(id, "mass_kg");
  EXPECT_NEAR(front.value, truth.tire_front.D, 0.03 * truth.tire_front.D);
  EXPECT_NEAR(rear.value, truth.tire_rear.D, 0.03 * truth.tire_rear.D);
  EXPECT_NEAR(mass.value, truth.mass, 0.05 * truth.mass);
  for (const IdentifiedParameter& p : id.parameters) {
    EXPECT_GT(p.std_error, 0.0) << p.key;
    EXPECT_LT(p.ci95_low, p.value);
    EXPECT_GT(p.ci95_high, p.value);
  }
  // The fit's weighted sum of squares (each channel over its nominal scale) does not grow.
  double relative = 0.0;
  for (const ChannelFit& c : id.channels) {
    relative += (c.rms_identified * c.rms_identified) / (c.rms_nominal * c.rms_nominal);
  }
  EXPECT_LE(relative, static_cast<double>(id.channels.size()) + 1e-9);
  EXPECT_EQ(id.vehicle.tire_front.D, front.value);
  EXPECT_EQ(id.vehicle.mass, mass.value);
}

// The lap's log as the car's state estimator would have written it: the plant section's
// Gaussian noise on the speeds and the yaw rate at every row (seeded).
std::vector<SimLogRow> withEstimationNoise(std::vector<SimLogRow> log, const PlantParams& plant) {
  std::mt19937 generator(7);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (SimLogRow& row : log) {
    row.vx += plant.speed_noise * unit(generator);
    row.vy += plant.speed_noise * unit(generator);
    row.r += plant.yaw_rate_noise * unit(generator);
  }
  return log;
}

VehicleIdentification identifyFromLap(const std::string& name, const VehicleParams& plant,
                                      bool noisy = false) {
  const SimResult& lap = lapOnTheFullPlant(name, plant);
  EXPECT_EQ(lap.status, SimStatus::Completed) << lap.message;
  const std::vector<SimLogRow> log =
      noisy ? withEstimationNoise(lap.log, fsg().vehicle.plant) : lap.log;
  return identifyVehicle(fsg().vehicle, motionSamples(log));
}

TEST(VehicleIdentification, TheNominalCarOnTheFullPlantIsFoundNominal) {
  const VehicleIdentification id = identifyFromLap("nominal", fsg().vehicle);
  expectIdentifies(fsg().vehicle, id);
}

TEST(VehicleIdentification, TenPercentLessGripOnBothAxlesIsFound) {
  VehicleParams plant = fsg().vehicle;
  plant.tire_front.D *= 0.9;
  plant.tire_rear.D *= 0.9;
  expectIdentifies(plant, identifyFromLap("less grip", plant));
  // The same lap as the car's state estimator would have logged it.
  ASSERT_GT(fsg().vehicle.plant.speed_noise, 0.0);
  expectIdentifies(plant, identifyFromLap("less grip", plant, true));
}

TEST(VehicleIdentification, FifteenPercentMoreMassIsFound) {
  VehicleParams plant = fsg().vehicle;
  plant.mass *= 1.15;
  const VehicleIdentification id = identifyFromLap("more mass", plant);
  expectIdentifies(plant, id);
}

// Straight-line driving says nothing of the tyres' grip: refused, naming the parameter, rather
// than a value to plan with.
std::vector<MotionSample> straightLine(int rows) {
  std::vector<MotionSample> samples;
  for (int k = 0; k < rows; ++k) {
    MotionSample m;
    m.time = 0.025 * k;
    m.vx = 8.0 + 0.05 * k;
    m.T = 0.6;
    m.dvx = 2.0;
    samples.push_back(m);
  }
  return samples;
}

TEST(VehicleIdentification, AShortLogIsRefusedWithItsCount) {
  try {
    identifyVehicle(fsg().vehicle, straightLine(50));
    FAIL() << "identified from 50 rows";
  } catch (const IdentificationError& e) {
    EXPECT_NE(std::string(e.what()).find("50 usable rows"), std::string::npos) << e.what();
  }
}

TEST(VehicleIdentification, AStraightLineLogDoesNotDetermineTheGrip) {
  const std::vector<MotionSample> samples = straightLine(400);
  try {
    identifyVehicle(fsg().vehicle, samples);
    FAIL() << "identified the grip from a straight";
  } catch (const IdentificationError& e) {
    EXPECT_NE(std::string(e.what()).find("tire_front.D"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pitwall
