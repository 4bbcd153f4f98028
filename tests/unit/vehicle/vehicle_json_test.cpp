#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/vehicle_error.hpp"
#include "solver/vehicle/vehicle_json.hpp"
#include "solver/vehicle/vehicle_schema.hpp"

namespace pitwall {
namespace {

using nlohmann::json;

// Runs `f` and returns the VehicleError it throws; fails the test if it throws nothing.
template <class F>
VehicleError errorOf(F&& f) {
  try {
    f();
  } catch (const VehicleError& e) {
    return e;
  }
  ADD_FAILURE() << "no VehicleError thrown";
  return VehicleError("", "none");
}

void expectSameParams(const VehicleParams& a, const VehicleParams& b) {
  EXPECT_EQ(a.name, b.name);
  VehicleParams ca = a, cb = b;
  for (const VehicleField& f : vehicleFields()) {
    EXPECT_EQ(f.member(ca), f.member(cb)) << f.path;
  }
}

TEST(VehicleJson, DefaultRoundTrips) {
  const VehicleParams original = defaultVehicle();
  const json document = vehicleToJson(original);
  expectSameParams(vehicleFromJson(document), original);
  expectSameParams(parseVehicleJson(document.dump(2)), original);
}

TEST(VehicleJson, NonDefaultValuesRoundTrip) {
  VehicleParams v = defaultVehicle();
  v.name = "test car";
  v.mass = 231.5;
  v.tire_rear = {9.1, -1.2, 1.45};
  v.mpc_weights.heading_deviation = 0.37;
  v.vx_max = 17.0;
  expectSameParams(vehicleFromJson(vehicleToJson(v)), v);
}

TEST(VehicleJson, WritesEveryKeyWithUnitNames) {
  const json d = vehicleToJson(defaultVehicle());
  EXPECT_EQ(d.at("mass_kg"), 190.0);
  EXPECT_EQ(d.at("cog_to_front_axle_m"), 0.765);
  EXPECT_EQ(d.at("tire_front").at("B_per_rad"), 12.56);
  EXPECT_EQ(d.at("drag_coefficient_kg_per_m"), 0.7);
  EXPECT_EQ(d.at("lto_weights").size(), 3u);
  EXPECT_EQ(d.at("mpc_weights").size(), 5u);
  EXPECT_EQ(d.at("name"), "amz-gotthard");
}

TEST(VehicleJson, PartialFileInheritsDefaults) {
  const VehicleParams v = parseVehicleJson(R"({"mass_kg": 210, "tire_rear": {"D": 1.4}})");
  const VehicleParams d = defaultVehicle();
  EXPECT_DOUBLE_EQ(v.mass, 210.0);
  EXPECT_DOUBLE_EQ(v.tire_rear.D, 1.4);
  EXPECT_DOUBLE_EQ(v.tire_rear.B, d.tire_rear.B);  // sibling inside the same object
  EXPECT_DOUBLE_EQ(v.tire_rear.C, d.tire_rear.C);
  EXPECT_DOUBLE_EQ(v.yaw_inertia, d.yaw_inertia);
  EXPECT_EQ(v.name, d.name);
  expectSameParams(parseVehicleJson("{}"), d);
}

TEST(VehicleJson, UnknownKeySuggestsNearest) {
  const VehicleError typo = errorOf([] { parseVehicleJson(R"({"mass_kgg": 190})"); });
  EXPECT_EQ(typo.key(), "mass_kgg");
  EXPECT_NE(std::string(typo.what()).find("did you mean \"mass_kg\""), std::string::npos)
      << typo.what();

  const VehicleError noUnit = errorOf([] { parseVehicleJson(R"({"yaw_inertia": 110})"); });
  EXPECT_NE(std::string(noUnit.what()).find("\"yaw_inertia_kgm2\""), std::string::npos);

  const VehicleError alias = errorOf([] { parseVehicleJson(R"({"lf": 0.7})"); });
  EXPECT_NE(std::string(alias.what()).find("\"cog_to_front_axle_m\""), std::string::npos);

  const VehicleError nested = errorOf([] { parseVehicleJson(R"({"tire_front": {"B": 10}})"); });
  EXPECT_EQ(nested.key(), "tire_front.B");
  EXPECT_NE(std::string(nested.what()).find("\"tire_front.B_per_rad\""), std::string::npos);

  const VehicleError far = errorOf([] { parseVehicleJson(R"({"colour": "red"})"); });
  EXPECT_EQ(far.key(), "colour");
  EXPECT_EQ(std::string(far.what()).find("did you mean"), std::string::npos) << far.what();
}

TEST(VehicleJson, MalformedTextReportsLineAndColumn) {
  const std::string text = "{\n  \"mass_kg\": 190,\n  \"car_width_m\" 1.5\n}\n";
  const VehicleError e = errorOf([&] { parseVehicleJson(text); });
  EXPECT_EQ(e.key(), "");
  const std::string message = e.what();
  EXPECT_NE(message.find("line 3"), std::string::npos) << message;
  EXPECT_NE(message.find("column"), std::string::npos) << message;
  EXPECT_EQ(message.find("json.exception"), std::string::npos) << message;
}

TEST(VehicleJson, WrongTypesAreRejected) {
  EXPECT_EQ(errorOf([] { parseVehicleJson(R"({"mass_kg": "190"})"); }).key(), "mass_kg");
  EXPECT_EQ(errorOf([] { parseVehicleJson(R"({"mass_kg": true})"); }).key(), "mass_kg");
  EXPECT_EQ(errorOf([] { parseVehicleJson(R"({"mass_kg": [190]})"); }).key(), "mass_kg");
  EXPECT_EQ(errorOf([] { parseVehicleJson(R"({"tire_front": 1.6})"); }).key(), "tire_front");
  EXPECT_EQ(errorOf([] { parseVehicleJson(R"({"name": 7})"); }).key(), "name");
  EXPECT_EQ(errorOf([] { parseVehicleJson("[1, 2]"); }).key(), "");
}

TEST(VehicleJson, NonFiniteNumbersAreRejected) {
  // NaN/Infinity literals are not JSON; files that contain them fail to parse.
  EXPECT_EQ(errorOf([] { parseVehicleJson(R"({"mass_kg": NaN})"); }).key(), "");
  // nlohmann writes NaN as null: reading it back must name the key.
  const VehicleError asNull = errorOf([] { parseVehicleJson(R"({"mass_kg": null})"); });
  EXPECT_EQ(asNull.key(), "mass_kg");
  EXPECT_NE(std::string(asNull.what()).find("NaN"), std::string::npos);
  EXPECT_EQ(errorOf([] { parseVehicleJson(R"({"vx_max_mps": "Infinity"})"); }).key(), "vx_max_mps");
  // A json value built in code can hold a real NaN.
  json d = json::object();
  d["tire_rear"]["C"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(errorOf([&] { vehicleFromJson(d); }).key(), "tire_rear.C");
}

TEST(VehicleJson, OutOfRangeValueNamesKeyAndRange) {
  const VehicleError e = errorOf([] { parseVehicleJson(R"({"mass_kg": -5})"); });
  EXPECT_EQ(e.key(), "mass_kg");
  EXPECT_NE(std::string(e.what()).find("(0, 5000] kg"), std::string::npos) << e.what();
}

TEST(VehicleJson, LoadsFileAndNamesItInErrors) {
  const std::string good = testing::TempDir() + "vehicle_good.json";
  std::ofstream(good) << R"({"name": "file car", "car_length_m": 3.1})";
  const VehicleParams v = loadVehicleFile(good);
  EXPECT_EQ(v.name, "file car");
  EXPECT_DOUBLE_EQ(v.car_length, 3.1);

  const std::string bad = testing::TempDir() + "vehicle_bad.json";
  std::ofstream(bad) << R"({"car_length_m": 2900})";
  const VehicleError e = errorOf([&] { loadVehicleFile(bad); });
  EXPECT_EQ(e.key(), "car_length_m");
  EXPECT_EQ(std::string(e.what()).rfind(bad, 0), 0u) << e.what();

  EXPECT_EQ(errorOf([] { loadVehicleFile("/nonexistent/vehicle.json"); }).key(), "");
}

}  // namespace
}  // namespace pitwall
