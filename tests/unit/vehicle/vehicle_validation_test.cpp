#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/vehicle_error.hpp"
#include "solver/vehicle/vehicle_json.hpp"
#include "solver/vehicle/vehicle_schema.hpp"
#include "solver/vehicle/vehicle_validation.hpp"

namespace pitwall {
namespace {

using nlohmann::json;

struct BadValue {
  std::string path;     // JSON path, dotted
  double value;         // a value the rule must reject
  std::string message;  // expected part of the error message
};

// One rejected value per validation rule; the error must name the key and the accepted range.
const std::vector<BadValue> kBadValues = {
    {"mass_kg", 0.0, "(0, 5000] kg"},
    {"mass_kg", -190.0, "out of range"},
    {"mass_kg", 190000.0, "looks like wrong units"},
    {"yaw_inertia_kgm2", 0.0, "(0, 20000] kg m^2"},
    {"cog_to_front_axle_m", 0.0, "(0, 5] m"},
    {"cog_to_rear_axle_m", -0.765, "(0, 5] m"},
    {"cog_to_rear_axle_m", 765.0, "looks like wrong units"},
    {"car_length_m", 0.0, "(0, 10] m"},
    {"car_length_m", 2900.0, "looks like wrong units"},
    {"car_width_m", 0.0, "(0, 5] m"},
    {"edge_margin_m", -0.1, "[0, 2] m"},
    {"edge_margin_m", 100.0, "looks like wrong units"},
    {"gravity_mps2", 0.0, "(0, 30] m/s^2"},
    {"tire_front.B_per_rad", 0.0, "(0, 100] 1/rad"},
    {"tire_rear.B_per_rad", -12.56, "(0, 100] 1/rad"},
    {"tire_front.D", 0.0, "(0, 5]"},
    {"tire_rear.D", -1.6, "(0, 5]"},
    {"tire_front.D", 1500.0, "looks like wrong units"},
    {"tire_front.C", 0.0, "must be negative"},
    {"tire_rear.C", 0.0, "must be negative"},
    {"tire_front.C", 1.38, "must be negative"},
    {"tire_rear.C", -2.01, "[-2, 2]"},
    {"motor_force_n", 0.0, "(0, 100000] N"},
    {"rolling_resistance_n", -1.0, "[0, 10000] N"},
    {"drag_coefficient_kg_per_m", -0.7, "[0, 100] kg/m"},
    {"torque_vectoring_gain_nms_per_rad", -500.0, "[0, 100000] N m s/rad"},
    {"max_power_kw", -80.0, "[0, 2000] kW"},
    {"max_power_kw", 80000.0, "looks like wrong units"},
    {"drivetrain_efficiency", 0.0, "(0, 1]"},
    {"drivetrain_efficiency", 85.0, "looks like wrong units"},
    {"regen_efficiency", -0.1, "[0, 1]"},
    {"regen_efficiency", 60.0, "looks like wrong units"},
    {"friction_ellipse_long_weight", 0.0, "> 0"},
    {"friction_ellipse_scale", 0.0, "(0, 1.5]"},
    {"friction_ellipse_scale", 1.6, "(0, 1.5]"},
    {"steering_max_rad", 0.0, "(0, 1.2] rad"},
    {"steering_max_rad", 1.3, "out of range"},
    {"steering_max_rad", 25.0, "looks like wrong units"},
    {"steering_rate_max_rad_per_s", 0.0, "(0, 50] rad/s"},
    {"throttle_rate_max_per_s", 0.0, "(0, 1000] 1/s"},
    {"throttle_min", -2.0, "[-1, 1]"},
    {"throttle_max", 100.0, "looks like wrong units"},
    {"throttle_min", 1.0, "below throttle_max"},
    {"vx_min_mps", 0.0, "(0, 150] m/s"},
    {"vx_min_mps", 30.0, "below vx_max_mps"},
    {"vx_max_mps", 0.0, "(0, 150] m/s"},
    {"vx_max_mps", 108.0 * 3.6, "looks like wrong units"},
    {"lto_weights.steering_rate", -1e-3, ">= 0"},
    {"lto_weights.throttle_rate", -1e-4, ">= 0"},
    {"lto_weights.slip_angle", -1.0, ">= 0"},
    {"mpc_weights.lateral_deviation", -0.1, ">= 0"},
    {"mpc_weights.heading_deviation", -0.1, ">= 0"},
    {"mpc_weights.steering_rate", -1.0, ">= 0"},
    {"mpc_weights.throttle_rate", -1.0, ">= 0"},
    {"mpc_weights.slip_angle", -1.0, ">= 0"},
    {"plant.downforce_coefficient_kg_per_m", -1.0, "[0, 50] kg/m"},
    {"plant.drag_coefficient_kg_per_m", 51.0, "[0, 50] kg/m"},
    {"plant.aero_balance_front", 1.1, "[0, 1]"},
    {"plant.cog_height_m", -0.1, "[0, 2] m"},
    {"plant.cog_height_m", 262.0, "looks like wrong units"},
    {"plant.track_width_m", 0.0, "(0, 5] m"},
    {"plant.tire_E", 1.01, "[-10, 1]"},
    {"plant.steering_rate_limit_rad_per_s", 0.0, "(0, 50] rad/s"},
    {"plant.steering_time_constant_s", 30.0, "looks like wrong units"},
    {"plant.steering_dead_time_s", -0.01, "[0, 0.5] s"},
    {"plant.motor_time_constant_s", 1.5, "[0, 1] s"},
    {"plant.wheel_inertia_kgm2", -0.4, "[0, 10] kg m^2"},
    {"plant.wheel_radius_m", 0.0, "(0, 1.5] m"},
    {"plant.wheel_count", 9.0, "[0, 8]"},
    {"plant.estimation_latency_s", 0.6, "[0, 0.5] s"},
    {"plant.position_noise_m", -0.02, "[0, 5] m"},
    {"plant.heading_noise_rad", 2.0, "[0, 1] rad"},
    {"plant.speed_noise_mps", -1.0, "[0, 5] m/s"},
    {"plant.yaw_rate_noise_rad_per_s", 1.5, "[0, 1] rad/s"},
};

json documentWith(const std::string& path, double value) {
  std::string pointer = "/" + path;
  for (char& c : pointer) c = c == '.' ? '/' : c;
  json d = json::object();
  d[json::json_pointer(pointer)] = value;
  return d;
}

TEST(VehicleValidation, EveryRuleRejectsWithKeyAndRange) {
  for (const BadValue& bad : kBadValues) {
    SCOPED_TRACE(bad.path + " = " + std::to_string(bad.value));
    try {
      parseVehicleJson(documentWith(bad.path, bad.value).dump());
      ADD_FAILURE() << "accepted";
    } catch (const VehicleError& e) {
      EXPECT_EQ(e.key(), bad.path);
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(bad.path + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(bad.message), std::string::npos) << message;
    }
  }
}

TEST(VehicleValidation, EveryNumericFieldHasARule) {
  // A new field without a row in kBadValues would go untested.
  for (const VehicleField& f : vehicleFields()) {
    bool covered = false;
    for (const BadValue& bad : kBadValues) covered = covered || bad.path == f.path;
    EXPECT_TRUE(covered) << f.path;
  }
}

TEST(VehicleValidation, BoundaryValuesAreAccepted) {
  EXPECT_NO_THROW(parseVehicleJson(R"({"mass_kg": 5000, "car_length_m": 10,
      "friction_ellipse_scale": 1.5, "steering_max_rad": 1.2, "tire_front": {"C": -0.01},
      "tire_rear": {"C": -2}, "lto_weights": {"slip_angle": 0}, "throttle_min": 0.99,
      "max_power_kw": 0, "drivetrain_efficiency": 1, "regen_efficiency": 1})"));
}

TEST(VehicleValidation, ParamsBuiltInCodeAreChecked) {
  VehicleParams v = defaultVehicle();
  v.yaw_inertia = std::numeric_limits<double>::infinity();
  try {
    validate(v);
    ADD_FAILURE() << "accepted";
  } catch (const VehicleError& e) {
    EXPECT_EQ(e.key(), "yaw_inertia_kgm2");
    EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos);
  }
  v = defaultVehicle();
  v.vx_min = std::numeric_limits<double>::quiet_NaN();
  try {
    validate(v);
    ADD_FAILURE() << "accepted";
  } catch (const VehicleError& e) {
    EXPECT_EQ(e.key(), "vx_min_mps");
  }
}

}  // namespace
}  // namespace pitwall
