#include "tests/car/outside_plant/car_parameters.hpp"

#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace outside {
namespace {

double number(const nlohmann::json& root, const std::string& path, const std::string& file) {
  const nlohmann::json* node = &root;
  std::size_t begin = 0;
  while (begin <= path.size()) {
    const std::size_t dot = path.find('.', begin);
    const std::string key = path.substr(begin, dot == std::string::npos ? dot : dot - begin);
    if (!node->is_object() || !node->contains(key)) {
      throw std::runtime_error(file + ": key '" + path + "' is missing");
    }
    node = &(*node)[key];
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  if (!node->is_number()) throw std::runtime_error(file + ": key '" + path + "' is not a number");
  return node->get<double>();
}

}  // namespace

CarParameters readCarParameters(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open vehicle file " + path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  const auto get = [&](const std::string& key) { return number(j, key, path); };
  CarParameters c;
  c.mass = get("mass_kg");
  c.yaw_inertia = get("yaw_inertia_kgm2");
  c.lf = get("cog_to_front_axle_m");
  c.lr = get("cog_to_rear_axle_m");
  c.length = get("car_length_m");
  c.width = get("car_width_m");
  c.gravity = get("gravity_mps2");
  c.front = {get("tire_front.B_per_rad"), get("tire_front.C"), get("tire_front.D")};
  c.rear = {get("tire_rear.B_per_rad"), get("tire_rear.C"), get("tire_rear.D")};
  c.tyre_E = get("plant.tire_E");
  c.motor_force = get("motor_force_n");
  c.rolling_resistance = get("rolling_resistance_n");
  c.torque_vectoring_gain = get("torque_vectoring_gain_nms_per_rad");
  c.steering_max = get("steering_max_rad");
  c.steering_rate_max = get("plant.steering_rate_limit_rad_per_s");
  c.throttle_min = get("throttle_min");
  c.throttle_max = get("throttle_max");
  c.throttle_rate_max = get("throttle_rate_max_per_s");
  c.downforce = get("plant.downforce_coefficient_kg_per_m");
  c.drag = get("plant.drag_coefficient_kg_per_m");
  c.aero_front = get("plant.aero_balance_front");
  c.cog_height = get("plant.cog_height_m");
  c.track_width = get("plant.track_width_m");
  c.wheel_inertia = get("plant.wheel_inertia_kgm2");
  c.wheel_radius = get("plant.wheel_radius_m");
  c.wheel_count = get("plant.wheel_count");
  if (!(c.mass > 0.0) || !(c.yaw_inertia > 0.0) || !(c.wheelbase() > 0.0) ||
      !(c.track_width > 0.0)) {
    throw std::runtime_error(path + ": mass, yaw inertia, wheelbase and track width must be > 0");
  }
  return c;
}

}  // namespace outside
