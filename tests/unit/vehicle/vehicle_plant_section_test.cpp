// The `plant` section of the vehicle JSON: gotthard defaults, units in the keys, errors that
// name the key.
#include <gtest/gtest.h>

#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/vehicle_error.hpp"
#include "solver/vehicle/vehicle_json.hpp"

namespace pitwall {
namespace {

std::string keyOfError(const std::string& text) {
  try {
    parseVehicleJson(text);
  } catch (const VehicleError& e) {
    return e.key();
  }
  return "no error";
}

TEST(VehiclePlantSection, DefaultsAreGotthards) {
  const PlantParams p = defaultVehicle().plant;
  EXPECT_DOUBLE_EQ(p.downforce_coefficient, 1.22 * 2.6 * 0.6);  // car.yaml aero.C_Down
  EXPECT_DOUBLE_EQ(p.drag_coefficient, 0.7);                    // car.yaml aero.C_drag
  EXPECT_DOUBLE_EQ(p.cog_height, 0.262);                        // car.yaml h_cg
  EXPECT_DOUBLE_EQ(p.track_width, 1.2);                         // distances.yaml y = +-0.6
  EXPECT_DOUBLE_EQ(p.tire_E, -0.58);
  EXPECT_DOUBLE_EQ(p.wheel_inertia, 0.4);
  EXPECT_DOUBLE_EQ(p.wheel_radius, 0.231);
  EXPECT_DOUBLE_EQ(p.wheel_count, 4.0);
}

TEST(VehiclePlantSection, ReadsAndWritesWithUnitsInTheKeys) {
  const VehicleParams v = parseVehicleJson(
      R"({"plant": {"cog_height_m": 0.3, "steering_dead_time_s": 0.05, "tire_E": -0.2}})");
  EXPECT_DOUBLE_EQ(v.plant.cog_height, 0.3);
  EXPECT_DOUBLE_EQ(v.plant.steering_dead_time, 0.05);
  EXPECT_DOUBLE_EQ(v.plant.tire_E, -0.2);
  EXPECT_DOUBLE_EQ(v.plant.track_width, 1.2);  // the rest stays default
  const nlohmann::json out = vehicleToJson(v);
  EXPECT_DOUBLE_EQ(out.at("plant").at("cog_height_m").get<double>(), 0.3);
  EXPECT_EQ(parseVehicleJson(out.dump()).plant.steering_dead_time, 0.05);
}

TEST(VehiclePlantSection, ErrorsNameTheKey) {
  EXPECT_EQ(keyOfError(R"({"plant": {"cog_height_m": -0.1}})"), "plant.cog_height_m");
  EXPECT_EQ(keyOfError(R"({"plant": {"steering_dead_time_s": 25}})"), "plant.steering_dead_time_s");
  EXPECT_EQ(keyOfError(R"({"plant": {"tire_E": 1.5}})"), "plant.tire_E");
  EXPECT_EQ(keyOfError(R"({"plant": {"h_cg": 0.3}})"), "plant.h_cg");  // alias: suggests the key
  EXPECT_EQ(keyOfError(R"({"plant": 3})"), "plant");
}

}  // namespace
}  // namespace pitwall
