// A sweep's options (api/sweep_options.hpp) and its table's CSV (api/sweep_table.hpp), without a
// server: what the integration test cannot reach cheaply.
#include <gtest/gtest.h>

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
  job.state = "running";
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

}  // namespace
}  // namespace pitwall::api
