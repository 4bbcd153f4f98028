// The lap-time sensitivities of an LTO result (lap_time_sensitivity.hpp) against what the code
// did not compute them from: central differences of re-solves of the perturbed car at +-1%, on
// the solve's last grid, warm-started and at a tight tolerance (resolveLto). Within 2% or, for a
// tiny effect, 1e-4 s on the effect of 1%. Also: which keys count as entering each model, and the
// paths where there is nothing to report.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "solver/lto/lap_time_sensitivity.hpp"
#include "solver/lto/lto_solver.hpp"
#include "solver/lto/race_line_export.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_source.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/vehicle_schema.hpp"
#include "tests/unit/raceline/fsg_race_line.hpp"

namespace pitwall {
namespace {

struct NominalFsg {
  LtoOptions options;
  LtoResult result;
  LtoSolutionPoint point;
};

NominalFsg solveNominal(ModelKind model) {
  NominalFsg out;
  out.options.model = model;
  out.options.nodes = defaultLtoNodes(test::fsgTrack(), out.options.scheme);
  out.result = solveLto(test::fsgTrack(), defaultVehicle(), out.options, {}, &out.point);
  return out;
}

// FSG on its default grid, refined, with the paper's model (the library's default).
const NominalFsg& nominal() {
  static const NominalFsg n = solveNominal(ModelKind::Paper);
  return n;
}

// The same with the car model: the result a user gets from `pitwall lto` and LTO jobs.
const NominalFsg& nominalCar() {
  static const NominalFsg n = solveNominal(ModelKind::Car);
  return n;
}

const ParameterSensitivity* find(const LtoSensitivities& s, const std::string& key) {
  for (const ParameterSensitivity& p : s.parameters) {
    if (p.key == key) return &p;
  }
  return nullptr;
}

bool listed(const std::vector<std::string>& keys, const std::string& key) {
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

// Each key's value against the central difference of re-solves at +-1%.
void expectCentralDifferences(const NominalFsg& n, const std::vector<std::string>& keys) {
  ASSERT_TRUE(n.result.solved()) << n.result.message;
  const LtoSensitivities& s = n.result.sensitivities;
  ASSERT_TRUE(s.computed);
  EXPECT_TRUE(s.regularization_removed);
  LtoOptions check = n.options;
  check.sensitivities = false;
  check.tolerance = 1e-10;
  for (const std::string& key : keys) {
    SCOPED_TRACE(key);
    const ParameterSensitivity* p = find(s, key);
    ASSERT_NE(p, nullptr);
    ASSERT_TRUE(p->seconds_per_percent.has_value());
    double lap[2] = {0.0, 0.0};
    for (int side = 0; side < 2; ++side) {
      VehicleParams car = defaultVehicle();
      findVehicleField(key)->member(car) = p->value * (side == 0 ? 1.01 : 0.99);
      const LtoResult r = resolveLto(test::fsgTrack(), car, check, n.point);
      ASSERT_TRUE(r.solved()) << r.message;
      lap[side] = r.lap_time_s;
    }
    const double fd = (lap[0] - lap[1]) / 2.0;  // the effect of 1%
    EXPECT_NEAR(*p->seconds_per_percent, fd, std::max(0.02 * std::abs(fd), 1e-4))
        << "per unit " << p->seconds_per_unit;
  }
}

TEST(LapTimeSensitivity, MatchesCentralDifferencesOfResolvesOnFsg) {
  expectCentralDifferences(nominal(), {"mass_kg", "motor_force_n", "tire_front.D", "tire_rear.D",
                                       "drag_coefficient_kg_per_m", "car_width_m"});
}

// The car model's own terms (the plant section's aero, CoG height and track width enter it),
// and the mass, which they turn around: in the car model a heavier car is slower. All 36 keys
// that enter it pass at +-1% on FSG (tests/bench/bench_lto_sensitivity --model car).
TEST(LapTimeSensitivity, TheCarModelsMatchCentralDifferencesOfResolvesOnFsg) {
  expectCentralDifferences(
      nominalCar(), {"plant.cog_height_m", "plant.downforce_coefficient_kg_per_m",
                     "plant.aero_balance_front", "plant.track_width_m", "mass_kg", "tire_rear.D"});
  const ParameterSensitivity* mass = find(nominalCar().result.sensitivities, "mass_kg");
  ASSERT_NE(mass, nullptr);
  EXPECT_GT(*mass->seconds_per_percent, 0.0);
}

// The value is the lap's local slope. Where the optimal lap curves over 1% of the parameter, the
// +-1% difference is a secant of that curve and not the slope: the tyres' shape factors C on FSG
// differ from it by 20-30%. The slope lies between the two one-sided secants (the lap is convex
// or concave there over the step), and the central difference converges onto it as the step
// shrinks: within 2% at +-0.01%.
TEST(LapTimeSensitivity, IsTheLocalSlopeWhereTheLapCurvesOverOnePercent) {
  const NominalFsg& n = nominal();
  ASSERT_TRUE(n.result.solved()) << n.result.message;
  LtoOptions check = n.options;
  check.sensitivities = false;
  check.tolerance = 1e-10;
  const LtoResult centre = resolveLto(test::fsgTrack(), defaultVehicle(), check, n.point);
  ASSERT_TRUE(centre.solved()) << centre.message;
  for (const std::string key : {"tire_front.C", "tire_rear.C"}) {
    SCOPED_TRACE(key);
    const ParameterSensitivity* p = find(n.result.sensitivities, key);
    ASSERT_NE(p, nullptr);
    ASSERT_TRUE(p->seconds_per_percent.has_value());
    const auto lapAt = [&](double relative) {
      VehicleParams car = defaultVehicle();
      findVehicleField(key)->member(car) = p->value * (1.0 + relative);
      const LtoResult r = resolveLto(test::fsgTrack(), car, check, n.point);
      EXPECT_TRUE(r.solved()) << r.message;
      return r.lap_time_s;
    };
    // The effects of 1% from each side, and the central difference at +-1% and +-0.01%.
    const double forward = lapAt(0.01) - centre.lap_time_s;
    const double backward = centre.lap_time_s - lapAt(-0.01);
    const double secant = 0.5 * (forward + backward);
    const double fine = (lapAt(1e-4) - lapAt(-1e-4)) / 2e-2;
    const double value = *p->seconds_per_percent;
    EXPECT_GT(std::abs(value - secant), 0.1 * std::abs(secant)) << "the lap no longer curves here";
    EXPECT_GE(value, std::min(forward, backward));
    EXPECT_LE(value, std::max(forward, backward));
    EXPECT_NEAR(value, fine, 0.02 * std::abs(fine));
  }
}

// On the 21_05_2023 centre line the solution is degenerate (K does not factorise as it stands;
// Ipopt's regularisation delta_c = 1e-9 makes it): the regulariser's share is still removed,
// and the mass's value still matches the re-solves.
TEST(LapTimeSensitivity, RemovesTheRegularisersShareAtADegenerateSolution) {
  const Track track = Track::fromSource(
      loadTrackFile(std::string(PITWALL_DATA_DIR) +
                    "/tracks/epfl_track_database/21_05_2023/21_05_2023_center_line.csv"));
  LtoOptions options;
  options.nodes = defaultLtoNodes(track, options.scheme);
  LtoSolutionPoint point;
  const LtoResult r = solveLto(track, defaultVehicle(), options, {}, &point);
  ASSERT_TRUE(r.solved()) << r.message;
  ASSERT_TRUE(r.sensitivities.regularization_removed);
  // The adjoint was solved with the regularised factors and refined against K itself: its
  // residual in K is that of a solve of K (2.5e-5 of the right-hand side unrefined).
  EXPECT_GT(r.sensitivities.adjoint_delta_c, 0.0);
  EXPECT_GE(r.sensitivities.adjoint_refinements, 1);
  EXPECT_LT(r.sensitivities.adjoint_residual, 1e-11);
  const ParameterSensitivity* mass = find(r.sensitivities, "mass_kg");
  ASSERT_NE(mass, nullptr);
  LtoOptions check = options;
  check.sensitivities = false;
  check.tolerance = 1e-10;
  double lap[2] = {0.0, 0.0};
  for (int side = 0; side < 2; ++side) {
    VehicleParams car = defaultVehicle();
    car.mass = mass->value * (side == 0 ? 1.01 : 0.99);
    const LtoResult re = resolveLto(track, car, check, point);
    ASSERT_TRUE(re.solved()) << re.message;
    lap[side] = re.lap_time_s;
  }
  const double fd = (lap[0] - lap[1]) / 2.0;
  EXPECT_NEAR(*mass->seconds_per_percent, fd, std::max(0.02 * std::abs(fd), 1e-4));
  // The objective's derivative differs from it by more than the tolerance: the check can fail.
  EXPECT_GT(std::abs(mass->objective_seconds_per_unit * mass->value / 100.0 - fd),
            0.02 * std::abs(fd));
}

// The objective's regulariser is not negligible for every parameter: motor force buys a calmer
// throttle as much as time. The reported value must be the lap time's, not the objective's.
TEST(LapTimeSensitivity, RemovesTheRegularisersShare) {
  const ParameterSensitivity* p = find(nominal().result.sensitivities, "motor_force_n");
  ASSERT_NE(p, nullptr);
  EXPECT_GT(std::abs(p->objective_seconds_per_unit - p->seconds_per_unit),
            0.5 * std::abs(p->seconds_per_unit));
}

TEST(LapTimeSensitivity, ListsWhatEntersThePapersModel) {
  const LtoSensitivities& s = nominal().result.sensitivities;
  for (const char* key : {"mass_kg", "yaw_inertia_kgm2", "cog_to_front_axle_m", "tire_rear.C",
                          "edge_margin_m", "steering_rate_max_rad_per_s", "vx_max_mps"}) {
    EXPECT_NE(find(s, key), nullptr) << key;
  }
  // The plant section is the simulator's (and the car model's), not the paper's model.
  EXPECT_TRUE(listed(s.not_in_model, "plant.cog_height_m"));
  EXPECT_TRUE(listed(s.not_in_model, "plant.downforce_coefficient_kg_per_m"));
  EXPECT_EQ(find(s, "plant.cog_height_m"), nullptr);
  // The controllers' weights are neither: they are not the car.
  for (const ParameterSensitivity& p : s.parameters) {
    EXPECT_EQ(p.key.find("_weights."), std::string::npos) << p.key;
  }
  EXPECT_EQ(s.parameters.size() + s.not_in_model.size(), physicalVehicleKeys().size());
  // Largest effect of 1% first.
  for (std::size_t i = 1; i < s.parameters.size(); ++i) {
    if (!s.parameters[i].seconds_per_percent) continue;
    ASSERT_TRUE(s.parameters[i - 1].seconds_per_percent);
    EXPECT_GE(std::abs(*s.parameters[i - 1].seconds_per_percent),
              std::abs(*s.parameters[i].seconds_per_percent));
  }
}

TEST(LapTimeSensitivity, TheCarModelSeesAeroAndCogHeight) {
  LtoOptions options;
  options.model = ModelKind::Car;
  options.nodes = 200;
  const LtoResult r = solveLto(test::fsgTrack(), defaultVehicle(), options);
  ASSERT_TRUE(r.solved()) << r.message;
  const LtoSensitivities& s = r.sensitivities;
  ASSERT_TRUE(s.computed);
  for (const char* key :
       {"plant.cog_height_m", "plant.downforce_coefficient_kg_per_m", "plant.wheel_inertia_kgm2"}) {
    const ParameterSensitivity* p = find(s, key);
    ASSERT_NE(p, nullptr) << key;
    EXPECT_NE(p->seconds_per_unit, 0.0) << key;
  }
  // The model's lags are the MPC's; the LTO leaves them out.
  EXPECT_TRUE(listed(s.not_in_model, "plant.steering_time_constant_s"));
}

TEST(LapTimeSensitivity, JsonCarriesTheSortedTable) {
  const nlohmann::json j = ltoSummaryJson(nominal().result);
  ASSERT_TRUE(j.contains("sensitivities"));
  const nlohmann::json& s = j["sensitivities"];
  EXPECT_EQ(s["quantity"], "lap_time_s");
  ASSERT_TRUE(s["parameters"].is_array());
  ASSERT_FALSE(s["parameters"].empty());
  const nlohmann::json& first = s["parameters"][0];
  for (const char* member : {"key", "unit", "value", "s_per_unit", "s_per_percent"}) {
    EXPECT_TRUE(first.contains(member)) << member;
  }
  EXPECT_TRUE(s["not_in_model"].is_array());
}

TEST(LapTimeSensitivity, NoneWithoutAConvergedSolveOrWhenSwitchedOff) {
  LtoOptions options;
  options.nodes = 200;
  options.max_iterations = 2;
  EXPECT_FALSE(solveLto(test::fsgTrack(), defaultVehicle(), options).sensitivities.computed);
  options.max_iterations = 1000;
  options.sensitivities = false;
  const LtoResult off = solveLto(test::fsgTrack(), defaultVehicle(), options);
  ASSERT_TRUE(off.solved());
  EXPECT_FALSE(off.sensitivities.computed);
  EXPECT_FALSE(ltoSummaryJson(off).contains("sensitivities"));
}

// The adjoint factorises K with the solve's own analysis when it is handed over, else with one
// of its own (a chain with no border): the same system, so the same values, bit for bit.
TEST(LapTimeSensitivity, AnAnalysisOfItsOwnGivesTheSameValues) {
  const NominalFsg& n = nominal();
  ASSERT_TRUE(n.result.sensitivities.regularization_removed);
  const LtoSensitivities own = lapTimeSensitivities(defaultVehicle(), n.options, n.point.grid,
                                                    n.point.z, n.point.multipliers);
  ASSERT_TRUE(own.regularization_removed);
  ASSERT_EQ(own.parameters.size(), n.result.sensitivities.parameters.size());
  for (std::size_t i = 0; i < own.parameters.size(); ++i) {
    EXPECT_EQ(own.parameters[i].key, n.result.sensitivities.parameters[i].key);
    EXPECT_EQ(own.parameters[i].seconds_per_unit,
              n.result.sensitivities.parameters[i].seconds_per_unit)
        << own.parameters[i].key;
  }
}

TEST(LapTimeSensitivity, RejectsMultipliersOfAnotherGrid) {
  const NominalFsg& n = nominal();
  LtoMultipliers short_lambda = n.point.multipliers;
  short_lambda.lambda.pop_back();
  EXPECT_THROW(
      lapTimeSensitivities(defaultVehicle(), n.options, n.point.grid, n.point.z, short_lambda),
      std::invalid_argument);
  std::vector<double> short_z = n.point.z;
  short_z.pop_back();
  EXPECT_THROW(
      lapTimeSensitivities(defaultVehicle(), n.options, n.point.grid, short_z, n.point.multipliers),
      std::invalid_argument);
}

}  // namespace
}  // namespace pitwall
