#include "clients/car/command_message.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall::car {
namespace {

constexpr double kDt = 0.025;

TEST(CarCommand, IntegratesTheRatesOverOnePeriod) {
  const VehicleParams v = defaultVehicle();
  Command c;
  integrateCommand(v, 0.1, 0.2, Input{0.4, -2.0}, kDt, c);
  EXPECT_DOUBLE_EQ(c.steer_rate, 0.4);
  EXPECT_DOUBLE_EQ(c.throttle_rate, -2.0);
  EXPECT_DOUBLE_EQ(c.delta_cmd, 0.1 + kDt * 0.4);
  EXPECT_DOUBLE_EQ(c.T_cmd, 0.2 - kDt * 2.0);
}

TEST(CarCommand, ClampsRatesAndBoxes) {
  const VehicleParams v = defaultVehicle();
  Command c;
  integrateCommand(v, v.steering_max - 1e-3, v.throttle_max, Input{1e3, 1e3}, kDt, c);
  EXPECT_DOUBLE_EQ(c.steer_rate, v.steering_rate_max);
  EXPECT_DOUBLE_EQ(c.throttle_rate, v.throttle_rate_max);
  EXPECT_DOUBLE_EQ(c.delta_cmd, v.steering_max);
  EXPECT_DOUBLE_EQ(c.T_cmd, v.throttle_max);
  integrateCommand(v, -v.steering_max, v.throttle_min, Input{-1e3, -1e3}, kDt, c);
  EXPECT_DOUBLE_EQ(c.steer_rate, -v.steering_rate_max);
  EXPECT_DOUBLE_EQ(c.throttle_rate, -v.throttle_rate_max);
  EXPECT_DOUBLE_EQ(c.delta_cmd, -v.steering_max);
  EXPECT_DOUBLE_EQ(c.T_cmd, v.throttle_min);
  // A measured value outside the box (sensor offset) still gives a command inside it.
  integrateCommand(v, 2.0 * v.steering_max, 5.0, Input{0.0, 0.0}, kDt, c);
  EXPECT_DOUBLE_EQ(c.delta_cmd, v.steering_max);
  EXPECT_DOUBLE_EQ(c.T_cmd, v.throttle_max);
}

TEST(CarCommand, StopRampsSteeringToZeroAndThrottleToMinimumAtFullRate) {
  const VehicleParams v = defaultVehicle();
  const Input far = stopRates(v, 0.3, 0.8, kDt);
  EXPECT_DOUBLE_EQ(far.steer_rate, -v.steering_rate_max);
  EXPECT_DOUBLE_EQ(far.throttle_rate, -v.throttle_rate_max);
  const Input left = stopRates(v, -0.3, 0.0, kDt);
  EXPECT_DOUBLE_EQ(left.steer_rate, v.steering_rate_max);
  // Within one step of the target: exactly reach it, no overshoot.
  const Input near = stopRates(v, 0.01, v.throttle_min + 0.05, kDt);
  EXPECT_NEAR(0.01 + kDt * near.steer_rate, 0.0, 1e-15);
  EXPECT_NEAR(v.throttle_min + 0.05 + kDt * near.throttle_rate, v.throttle_min, 1e-15);
  // Repeated stops converge to delta = 0, T = throttle_min.
  double delta = 0.35;
  double T = v.throttle_max;
  Command c;
  for (int i = 0; i < 200; ++i) {
    integrateCommand(v, delta, T, stopRates(v, delta, T, kDt), kDt, c);
    EXPECT_LE(std::abs(c.delta_cmd), std::abs(delta));
    EXPECT_LE(c.T_cmd, T);
    delta = c.delta_cmd;
    T = c.T_cmd;
  }
  EXPECT_DOUBLE_EQ(delta, 0.0);
  EXPECT_DOUBLE_EQ(T, v.throttle_min);
}

TEST(CarCommand, FormatsOneJsonLineWithEveryKey) {
  Command c;
  c.has_time = true;
  c.t = 12.345;
  c.seq = 7;
  c.delta_cmd = -0.0125;
  c.T_cmd = 0.5;
  c.steer_rate = -0.5;
  c.throttle_rate = 2.0;
  c.ok = true;
  c.mode = CommandMode::Mpc;
  c.solve_ms = 0.42;
  c.qp_iterations = 9;
  const std::string line = formatCommand(c);
  ASSERT_FALSE(line.empty());
  EXPECT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1);
  EXPECT_EQ(line,
            "{\"t\":12.345,\"seq\":7,\"delta_cmd\":-0.0125,\"T_cmd\":0.5,\"steer_rate\":-0.5,"
            "\"throttle_rate\":2,\"ok\":true,\"mode\":\"mpc\",\"solve_ms\":0.42,"
            "\"qp_iterations\":9}\n");
  const auto j = nlohmann::json::parse(line);
  EXPECT_EQ(j.size(), 10u);
}

TEST(CarCommand, UnknownTimeAndNonFiniteNumbersAreNull) {
  Command c;
  c.seq = 3;
  c.mode = CommandMode::Stop;
  c.delta_cmd = std::numeric_limits<double>::quiet_NaN();
  c.steer_rate = -0.0;
  const auto j = nlohmann::json::parse(formatCommand(c));
  EXPECT_TRUE(j["t"].is_null());
  EXPECT_TRUE(j["delta_cmd"].is_null());
  EXPECT_EQ(j["mode"], "stop");
  EXPECT_EQ(j["ok"], false);
  EXPECT_EQ(formatCommand(c).find("-0"), std::string::npos);
}

TEST(CarCommand, TooSmallBufferWritesNothing) {
  Command c;
  char buf[16];
  EXPECT_EQ(formatCommand(c, buf, sizeof buf), 0u);
  EXPECT_EQ(formatCommand(c, buf, 0), 0u);
}

TEST(CarCommand, ModeNames) {
  EXPECT_STREQ(toString(CommandMode::Mpc), "mpc");
  EXPECT_STREQ(toString(CommandMode::Fallback), "fallback");
  EXPECT_STREQ(toString(CommandMode::Stop), "stop");
}

}  // namespace
}  // namespace pitwall::car
