#include "solver/vehicle/vehicle_schema.hpp"

#include <limits>

#include "solver/vehicle/plant_fields.hpp"

namespace pitwall {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 6.283185307179586;

// (0, hi]; anything above hi is read as a unit mistake, because hi is far beyond any car.
constexpr ParamRange positiveUpTo(double hi) {
  return {0.0, true, hi, false, hi};
}
constexpr ParamRange nonNegativeUpTo(double hi) {
  return {0.0, false, hi, false, hi};
}
constexpr ParamRange nonNegative() {
  return {0.0, false, kInf, false, kInf};
}

std::vector<VehicleField> tireFields(bool front) {
  // The accessors are plain function pointers (captureless lambdas), so each axle gets its own.
  const std::string group = front ? "tire_front" : "tire_rear";
  using Ref = double& (*)(VehicleParams&);
  const Ref b = front ? Ref([](VehicleParams& v) -> double& { return v.tire_front.B; })
                      : Ref([](VehicleParams& v) -> double& { return v.tire_rear.B; });
  const Ref c = front ? Ref([](VehicleParams& v) -> double& { return v.tire_front.C; })
                      : Ref([](VehicleParams& v) -> double& { return v.tire_rear.C; });
  const Ref d = front ? Ref([](VehicleParams& v) -> double& { return v.tire_front.D; })
                      : Ref([](VehicleParams& v) -> double& { return v.tire_rear.D; });
  const std::string axle = front ? "F" : "R";
  return {
      // Pacejka B beyond 100 /rad would peak below 0.6 deg of slip: no real tyre does that.
      {group + ".B_per_rad", "1/rad", b, positiveUpTo(100.0), {"B", "B" + axle}},
      // |C| <= 2 keeps sin(C atan(B alpha)) single-peaked; C == 0 is rejected separately.
      {group + ".C", "-", c, {-2.0, false, 2.0, false, kInf}, {"C" + axle}},
      // D multiplies the normal load; a D in newtons (MPCC files: 1500) is caught by unitsAbove.
      {group + ".D", "-", d, positiveUpTo(5.0), {"mu", "D" + axle}},
  };
}

std::vector<VehicleField> buildFields() {
  std::vector<VehicleField> f = {
      {"mass_kg",
       "kg",
       [](VehicleParams& v) -> double& { return v.mass; },
       positiveUpTo(5000.0),
       {"mass", "m"}},
      {"yaw_inertia_kgm2",
       "kg m^2",
       [](VehicleParams& v) -> double& { return v.yaw_inertia; },
       positiveUpTo(20000.0),
       {"yaw_inertia", "I_z", "Iz"}},
      {"cog_to_front_axle_m",
       "m",
       [](VehicleParams& v) -> double& { return v.lf; },
       positiveUpTo(5.0),
       {"lf", "l_F"}},
      {"cog_to_rear_axle_m",
       "m",
       [](VehicleParams& v) -> double& { return v.lr; },
       positiveUpTo(5.0),
       {"lr", "l_R"}},
      {"car_length_m",
       "m",
       [](VehicleParams& v) -> double& { return v.car_length; },
       positiveUpTo(10.0),
       {"car_length", "car_l", "L_c"}},
      {"car_width_m",
       "m",
       [](VehicleParams& v) -> double& { return v.car_width; },
       positiveUpTo(5.0),
       {"car_width", "car_w", "W_c"}},
      {"edge_margin_m",
       "m",
       [](VehicleParams& v) -> double& { return v.edge_margin; },
       nonNegativeUpTo(2.0),
       {"track_margin", "track_margin_m", "margin"}},
      {"gravity_mps2",
       "m/s^2",
       [](VehicleParams& v) -> double& { return v.gravity; },
       positiveUpTo(30.0),
       {"gravity", "g"}},
  };
  for (auto& t : tireFields(true)) f.push_back(t);
  for (auto& t : tireFields(false)) f.push_back(t);
  const std::vector<VehicleField> rest = {
      {"motor_force_n",
       "N",
       [](VehicleParams& v) -> double& { return v.motor_force; },
       positiveUpTo(1e5),
       {"motor_force", "C_m", "Cm", "Cm1"}},
      {"rolling_resistance_n",
       "N",
       [](VehicleParams& v) -> double& { return v.rolling_resistance; },
       nonNegativeUpTo(1e4),
       {"rolling_resistance", "C_r0", "Cr0"}},
      {"drag_coefficient_kg_per_m",
       "kg/m",
       [](VehicleParams& v) -> double& { return v.drag_coefficient; },
       nonNegativeUpTo(100.0),
       {"drag_coefficient", "C_r2", "Cr2", "c_drag"}},
      {"torque_vectoring_gain_nms_per_rad",
       "N m s/rad",
       [](VehicleParams& v) -> double& { return v.torque_vectoring_gain; },
       nonNegativeUpTo(1e5),
       {"torque_vectoring_gain", "p_tv", "K_p"}},
      // 0 is no limit; above 2 MW the number is most likely in watts.
      {"max_power_kw",
       "kW",
       [](VehicleParams& v) -> double& { return v.max_power_kw; },
       {0.0, false, 2000.0, false, 2000.0},
       {"power_max", "max_power", "P_max"}},
      {"drivetrain_efficiency",
       "-",
       [](VehicleParams& v) -> double& { return v.drivetrain_efficiency; },
       {0.0, true, 1.0, false, 1.0},
       {"efficiency", "eta", "eta_drive"}},
      {"regen_efficiency",
       "-",
       [](VehicleParams& v) -> double& { return v.regen_efficiency; },
       {0.0, false, 1.0, false, 1.0},
       {"eta_regen", "recuperation_efficiency"}},
      {"friction_ellipse_long_weight",
       "-",
       [](VehicleParams& v) -> double& { return v.ellipse_long_weight; },
       {0.0, true, kInf, false, kInf},
       {"ellipse_long_weight", "rho_long", "E_long"}},
      {"friction_ellipse_scale",
       "-",
       [](VehicleParams& v) -> double& { return v.ellipse_scale; },
       {0.0, true, 1.5, false, kInf},
       {"ellipse_scale", "lambda", "E_eps"}},
      // Above a full turn the number is almost surely in degrees.
      {"steering_max_rad",
       "rad",
       [](VehicleParams& v) -> double& { return v.steering_max; },
       {0.0, true, 1.2, false, kTwoPi},
       {"steering_max", "delta_max"}},
      {"steering_rate_max_rad_per_s",
       "rad/s",
       [](VehicleParams& v) -> double& { return v.steering_rate_max; },
       positiveUpTo(50.0),
       {"steering_rate_max", "ddelta_max"}},
      {"throttle_min",
       "-",
       [](VehicleParams& v) -> double& { return v.throttle_min; },
       {-1.0, false, 1.0, false, 1.0},
       {"T_min"}},
      {"throttle_max",
       "-",
       [](VehicleParams& v) -> double& { return v.throttle_max; },
       {-1.0, false, 1.0, false, 1.0},
       {"T_max"}},
      {"throttle_rate_max_per_s",
       "1/s",
       [](VehicleParams& v) -> double& { return v.throttle_rate_max; },
       positiveUpTo(1000.0),
       {"throttle_rate_max", "dT_max"}},
      // 150 m/s is 540 km/h: a larger number is most likely km/h.
      {"vx_min_mps",
       "m/s",
       [](VehicleParams& v) -> double& { return v.vx_min; },
       positiveUpTo(150.0),
       {"vx_min", "v_min"}},
      {"vx_max_mps",
       "m/s",
       [](VehicleParams& v) -> double& { return v.vx_max; },
       positiveUpTo(150.0),
       {"vx_max", "v_max", "vmax"}},
      {"lto_weights.steering_rate",
       "-",
       [](VehicleParams& v) -> double& { return v.lto_weights.steering_rate; },
       nonNegative(),
       {"R_delta"}},
      {"lto_weights.throttle_rate",
       "-",
       [](VehicleParams& v) -> double& { return v.lto_weights.throttle_rate; },
       nonNegative(),
       {"R_T"}},
      {"lto_weights.slip_angle",
       "-",
       [](VehicleParams& v) -> double& { return v.lto_weights.slip_angle; },
       nonNegative(),
       {"q_beta"}},
      {"mpc_weights.lateral_deviation",
       "-",
       [](VehicleParams& v) -> double& { return v.mpc_weights.lateral_deviation; },
       nonNegative(),
       {"q_n"}},
      {"mpc_weights.heading_deviation",
       "-",
       [](VehicleParams& v) -> double& { return v.mpc_weights.heading_deviation; },
       nonNegative(),
       {"q_mu"}},
      {"mpc_weights.steering_rate",
       "-",
       [](VehicleParams& v) -> double& { return v.mpc_weights.steering_rate; },
       nonNegative(),
       {"R_delta"}},
      {"mpc_weights.throttle_rate",
       "-",
       [](VehicleParams& v) -> double& { return v.mpc_weights.throttle_rate; },
       nonNegative(),
       {"R_T"}},
      {"mpc_weights.slip_angle",
       "-",
       [](VehicleParams& v) -> double& { return v.mpc_weights.slip_angle; },
       nonNegative(),
       {"q_beta"}},
  };
  f.insert(f.end(), rest.begin(), rest.end());
  const std::vector<VehicleField> plant = plantFields();
  f.insert(f.end(), plant.begin(), plant.end());
  return f;
}

}  // namespace

const std::vector<VehicleField>& vehicleFields() {
  static const std::vector<VehicleField> fields = buildFields();
  return fields;
}

const VehicleField* findVehicleField(std::string_view path) {
  for (const VehicleField& f : vehicleFields()) {
    if (f.path == path) return &f;
  }
  return nullptr;
}

}  // namespace pitwall
