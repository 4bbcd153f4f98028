#include <gtest/gtest.h>

#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/vehicle_validation.hpp"

namespace pitwall {
namespace {

TEST(VehicleDefault, MatchesFssimGotthard) {
  const VehicleParams v = defaultVehicle();
  EXPECT_DOUBLE_EQ(v.mass, 190.0);
  EXPECT_DOUBLE_EQ(v.yaw_inertia, 110.0);
  // fssim splits its 1.53 m wheelbase with w_front = 0.5, not the 1.22 m of b_F/b_R.
  EXPECT_DOUBLE_EQ(v.wheelbase(), 1.53);
  EXPECT_DOUBLE_EQ(v.lf, v.lr);
  EXPECT_DOUBLE_EQ(v.tire_front.B, 12.56);
  EXPECT_DOUBLE_EQ(v.tire_front.C, -1.38);
  EXPECT_DOUBLE_EQ(v.tire_front.D, 1.60);
  EXPECT_DOUBLE_EQ(v.motor_force, 5000.0);
  EXPECT_DOUBLE_EQ(v.rolling_resistance, 180.0);
  EXPECT_DOUBLE_EQ(v.drag_coefficient, 0.7);
  EXPECT_DOUBLE_EQ(v.torque_vectoring_gain, 500.0);
}

TEST(VehicleDefault, PassesValidation) {
  EXPECT_NO_THROW(validate(defaultVehicle()));
}

TEST(VehicleDefault, NormalLoadsSplitByLeverArms) {
  VehicleParams v = defaultVehicle();
  v.lf = 0.9;
  v.lr = 0.6;
  const double weight = v.mass * v.gravity;
  EXPECT_DOUBLE_EQ(v.normalLoadFront(), 0.6 / 1.5 * weight);
  EXPECT_DOUBLE_EQ(v.normalLoadRear(), 0.9 / 1.5 * weight);
  EXPECT_NEAR(v.normalLoadFront() + v.normalLoadRear(), weight, 1e-9);
  // The CoG nearer the rear axle puts more load on it.
  EXPECT_GT(v.normalLoadRear(), v.normalLoadFront());
}

TEST(VehicleDefault, PeakLateralAccelerationNearPaper) {
  // lambda D g is the largest lateral acceleration the friction ellipse admits: ~12.5 m/s^2.
  const VehicleParams v = defaultVehicle();
  const double aMax = v.ellipse_scale * v.tire_front.D * v.gravity;
  EXPECT_NEAR(aMax, 12.5, 0.2);
}

}  // namespace
}  // namespace pitwall
