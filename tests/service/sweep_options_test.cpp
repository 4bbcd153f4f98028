// A sweep's options (api/sweep_options.hpp) and its table's CSV (api/sweep_table.hpp), without a
// server: what the integration test cannot reach cheaply.
#include <gtest/gtest.h>

#include "api/frontier_options.hpp"
#include "api/problem.hpp"
#include "api/sweep_options.hpp"
#include "api/sweep_table.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall::api {
namespace {

using nlohmann::json;

json sweepOf(const json& params) {
  return {{"params", params}};
}

ApiError refusal(const json& options) {
  try {
    normalizeSweepOptions(options, defaultVehicle(), WorkerBounds{});
  } catch (const ApiError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << options.dump();
  return ApiError(0, "", "", "");
}

TEST(SweepOptions, AChecksBetweenParametersHoldsAtEveryCornerOfTheBox) {
  // vx_min alone in range, but past the car's vx_max at the far end: named with the range.
  const double vx_max = defaultVehicle().vx_max;
  const ApiError e = refusal(
      sweepOf({{{"name", "vx_min_mps"}, {"from", 1.0}, {"to", vx_max + 1.0}, {"points", 3}}}));
  EXPECT_EQ(e.status(), 400);
  EXPECT_EQ(e.type(), "out_of_range");
  EXPECT_EQ(e.extra()["key"], "vx_min_mps");
  EXPECT_NE(std::string(e.what()).find("must be below vx_max_mps"), std::string::npos) << e.what();
}

TEST(SweepOptions, AnIntegerOptionTakesWholeValuesOnly) {
  const ApiError e =
      refusal(sweepOf({{{"name", "max_iterations"}, {"from", 100}, {"to", 101}, {"points", 3}}}));
  EXPECT_EQ(e.type(), "out_of_range");
  EXPECT_NE(std::string(e.what()).find("not a whole number"), std::string::npos) << e.what();
}

TEST(SweepOptions, AnLtoOptionIsSweptInTheOptionsAVehicleFieldInTheCar) {
  const json stored = normalizeSweepOptions(
      sweepOf({{{"name", "options.vx_max_mps"}, {"from", 15}, {"to", 25}, {"points", 3}},
               {{"name", "tire_rear.D"}, {"from", 1.2}, {"to", 1.6}, {"points", 2}}}),
      defaultVehicle(), WorkerBounds{});
  EXPECT_EQ(stored["params"][0]["kind"], "lto_option");
  EXPECT_EQ(stored["params"][1]["kind"], "vehicle");
  EXPECT_EQ(stored["scheme"], "hermite-simpson");  // the LTO options, defaults filled in
  const SweepSpec spec = sweepSpecFromJson(stored);
  EXPECT_EQ(spec.points(), 6);
  VehicleParams car = defaultVehicle();
  json lto;
  applySweepPoint(spec, 5, car, lto);  // axis 0 major: (25 m/s, D 1.6)
  EXPECT_EQ(lto["vx_max_mps"], 25.0);
  EXPECT_EQ(car.tire_rear.D, 1.6);
  EXPECT_EQ(car.tire_front.D, defaultVehicle().tire_front.D);
  EXPECT_FALSE(lto.contains("params"));
  // Without the prefix the name is the vehicle's own field (vx_max_mps is both).
  const json vehicle_field = normalizeSweepOptions(
      sweepOf({{{"name", "vx_max_mps"}, {"from", 15}, {"to", 25}, {"points", 3}}}),
      defaultVehicle(), WorkerBounds{});
  EXPECT_EQ(vehicle_field["params"][0]["kind"], "vehicle");
}

TEST(SweepTable, PendingPointsAreRowsAndTextWithCommasIsQuoted) {
  const json stored = normalizeSweepOptions(
      sweepOf({{{"name", "mass_kg"}, {"from", 150}, {"to", 250}, {"points", 2}}}), defaultVehicle(),
      WorkerBounds{});
  storage::JobRecord job;
  job.id = 7;
  job.state = storage::JobState::Running;
  storage::SweepPointRecord failed;
  failed.point = 1;
  failed.part_job_id = 8;
  failed.state = "failed";
  failed.summary = json{{"message", "Ipopt failed: a, \"b\""}, {"iterations", 3}}.dump();
  const json table = sweepTableJson(job, sweepSpecFromJson(stored), {failed});
  EXPECT_EQ(table["pending"], 1);
  EXPECT_EQ(table["failed"], 1);
  const std::string csv = sweepTableCsv(table);
  EXPECT_EQ(csv,
            "point,mass_kg,state,lap_time_s,s_per_unit:mass_kg,iterations,nodes,solve_time_s,"
            "warm_start,error\n"
            "0,150,pending,,,,,,,\n"
            "1,250,failed,,,3,,,,\"Ipopt failed: a, \"\"b\"\"\"\n");
}

// A frontier is stored as the sweep of the budget; its rows carry the energy used and the
// seconds per kWh of solved points only (a failed point's summary may hold a multiplier of a
// solve that did not converge).
TEST(SweepTable, AFrontiersRowsCarryTheEnergyUsedAndSecondsPerKwh) {
  const json stored =
      normalizeFrontierOptions({{"energy", {{"from", 0.05}, {"to", 0.07}, {"points", 3}}}},
                               defaultVehicle(), WorkerBounds{}, 300.0);
  EXPECT_EQ(stored["params"][0]["name"], "energy_per_lap_kwh");
  EXPECT_EQ(stored["params"][0]["kind"], "lto_option");
  EXPECT_FALSE(stored.contains("energy"));
  const SweepSpec spec = sweepSpecFromJson(stored);
  storage::JobRecord job;
  job.id = 9;
  job.type = "frontier";
  storage::SweepPointRecord solved;
  solved.point = 0;
  solved.state = "solved";
  solved.lap_time_s = 19.9;
  solved.summary = json{{"energy_per_lap_kwh", 0.0499}, {"seconds_per_kwh", -70.5}}.dump();
  storage::SweepPointRecord failed;
  failed.point = 1;
  failed.state = "failed";
  failed.summary = json{{"energy_per_lap_kwh", 0.07}, {"seconds_per_kwh", -1.0}}.dump();
  const json table = sweepTableJson(job, spec, {solved, failed});
  EXPECT_EQ(table["type"], "frontier");
  EXPECT_TRUE(table["energy_budget"].get<bool>());
  EXPECT_EQ(table["points"][0]["energy_per_lap_kwh"], 0.0499);
  EXPECT_EQ(table["points"][0]["seconds_per_kwh"], -70.5);
  EXPECT_EQ(table["points"][0]["s_per_unit"]["energy_per_lap_kwh"], -70.5);
  EXPECT_TRUE(table["points"][1]["seconds_per_kwh"].is_null());
  EXPECT_TRUE(table["points"][1]["s_per_unit"]["energy_per_lap_kwh"].is_null());
  EXPECT_TRUE(table["points"][2]["energy_per_lap_kwh"].is_null());  // pending
  const std::string csv = sweepTableCsv(table);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "point,energy_per_lap_kwh,state,lap_time_s,s_per_unit:energy_per_lap_kwh,"
            "used:energy_per_lap_kwh,seconds_per_kwh,iterations,nodes,solve_time_s,warm_start,"
            "error");
  EXPECT_NE(csv.find("\n0,0.05,solved,19.9,-70.5,0.0499,-70.5,"), std::string::npos) << csv;
}

TEST(FrontierOptions, ABudgetBelowTheLeastOfTheShortestPathIsRefusedNamingBoth) {
  // 100 km at the default car's minimum speed take far more than 0.002 kWh.
  const json options = {{"energy", {{"from", 0.002}, {"to", 0.07}, {"points", 3}}}};
  try {
    normalizeFrontierOptions(options, defaultVehicle(), WorkerBounds{}, 1e5);
    ADD_FAILURE() << "accepted";
  } catch (const ApiError& e) {
    EXPECT_EQ(e.status(), 400);
    EXPECT_EQ(e.type(), "budget_below_least");
    EXPECT_GT(e.extra()["least_kwh"].get<double>(), 0.002);
    EXPECT_NE(std::string(e.what()).find("options.energy.from"), std::string::npos) << e.what();
  }
  // Without the track's fact the worker judges it.
  EXPECT_NO_THROW(
      normalizeFrontierOptions(options, defaultVehicle(), WorkerBounds{}, std::nullopt));
  // Outside the budget option's own range: named at the frontier's field.
  try {
    normalizeFrontierOptions({{"energy", {{"from", 1e-5}, {"to", 0.07}, {"points", 3}}}},
                             defaultVehicle(), WorkerBounds{}, std::nullopt);
    ADD_FAILURE() << "accepted 1e-5 kWh";
  } catch (const ApiError& e) {
    EXPECT_EQ(e.extra()["field"], "options.energy.from") << e.what();
  }
}

}  // namespace
}  // namespace pitwall::api
