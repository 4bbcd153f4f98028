#include "clients/car/car_loop.hpp"

#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall::car {
namespace {

// Answers with fixed rates and, like MPC-Curv, targets of its own: integrated from the first
// state's delta/T after a reset. Can be told to fail its QP, throw, return NaN or no targets.
class FakeController : public Controller {
 public:
  enum class Behaviour { Ok, QpFails, Throws, NaN, NoTargets, NaNTarget };
  Behaviour behaviour = Behaviour::Ok;
  int calls = 0;
  int resets = 0;
  CarState last;

  ControlOutput control(const CarState& state) override {
    ++calls;
    last = state;
    ControlOutput out;
    out.u = {0.5, 1.0};
    out.solve_time_s = 0.002;
    out.iterations = 12;
    switch (behaviour) {
      case Behaviour::Ok: break;
      case Behaviour::QpFails:
        out.ok = false;
        out.u = {-0.1, -2.0};
        break;
      case Behaviour::Throws: throw std::runtime_error("boom");
      case Behaviour::NaN: out.u.steer_rate = std::numeric_limits<double>::quiet_NaN(); break;
      case Behaviour::NoTargets:
      case Behaviour::NaNTarget: break;
    }
    if (!has_targets_) {
      delta_ = state.delta;
      T_ = state.T;
      has_targets_ = true;
    }
    delta_ += 0.025 * out.u.steer_rate;
    T_ += 0.025 * out.u.throttle_rate;
    out.has_targets = behaviour != Behaviour::NoTargets;
    out.delta_target =
        behaviour == Behaviour::NaNTarget ? std::numeric_limits<double>::quiet_NaN() : delta_;
    out.T_target = T_;
    return out;
  }
  void reset() override {
    ++resets;
    has_targets_ = false;
  }

 private:
  bool has_targets_ = false;
  double delta_ = 0.0;
  double T_ = 0.0;
};

StateMessage state(double t, double delta = 0.0, double T = 0.2) {
  StateMessage m;
  m.ok = true;
  m.has_time = true;
  m.state.time = t;
  m.state.vx = 10.0;
  m.state.delta = delta;
  m.state.T = T;
  return m;
}

StateMessage malformed(const char* field) {
  StateMessage m;
  m.field = field;
  m.error = std::string("field '") + field + "' is missing";
  return m;
}

class CarLoopTest : public ::testing::Test {
 protected:
  VehicleParams vehicle = defaultVehicle();
  FakeController controller;
  CarLoop loop{vehicle, controller, LoopSettings{0.025, 0.1}};
};

// The targets are the controller's: with the measured angle stuck at 0.01 (a lagging steering)
// they keep leading it, step by step; measured + dt x rate would stay at 0.0225.
TEST_F(CarLoopTest, FreshStatesGetTheControllersCommand) {
  for (int i = 0; i < 5; ++i) {
    const Command& c = loop.step(state(0.025 * i, 0.01, 0.2));
    EXPECT_EQ(c.mode, CommandMode::Mpc);
    EXPECT_TRUE(c.ok);
    EXPECT_EQ(c.seq, i + 1);
    EXPECT_DOUBLE_EQ(c.t, 0.025 * i);
    EXPECT_DOUBLE_EQ(c.steer_rate, 0.5);
    EXPECT_NEAR(c.delta_cmd, 0.01 + (i + 1) * 0.025 * 0.5, 1e-12);
    EXPECT_NEAR(c.T_cmd, 0.2 + (i + 1) * 0.025 * 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(c.solve_ms, 2.0);
    EXPECT_EQ(c.qp_iterations, 12);
    EXPECT_TRUE(loop.lastNotice().empty());
  }
  EXPECT_EQ(controller.calls, 5);
  EXPECT_EQ(controller.resets, 0);
}

TEST_F(CarLoopTest, MalformedGivesStopResetsAndNamesTheField) {
  loop.step(state(0.0, 0.1, 0.5));
  const Command c = loop.step(malformed("vx"));
  EXPECT_EQ(c.mode, CommandMode::Stop);
  EXPECT_FALSE(c.ok);
  EXPECT_FALSE(c.has_time);
  EXPECT_EQ(c.seq, 2);
  EXPECT_EQ(controller.resets, 1);
  EXPECT_EQ(controller.calls, 1);  // the controller never sees a malformed state
  EXPECT_EQ(loop.lastReason(), StopReason::Malformed);
  EXPECT_NE(loop.lastNotice().find("'vx'"), std::string::npos) << loop.lastNotice();
  // Ramp from the previous command: delta_cmd 0.1125, T_cmd 0.525.
  EXPECT_DOUBLE_EQ(c.steer_rate, -vehicle.steering_rate_max);
  EXPECT_DOUBLE_EQ(c.throttle_rate, -vehicle.throttle_rate_max);
  EXPECT_NEAR(c.delta_cmd, 0.1125 - 0.025 * vehicle.steering_rate_max, 1e-12);
  EXPECT_NEAR(c.T_cmd, 0.525 - 0.025 * vehicle.throttle_rate_max, 1e-12);
}

TEST_F(CarLoopTest, ConsecutiveStopsFormOneRampToFullBrake) {
  loop.step(state(0.0, 0.2, 1.0));
  double delta = 1.0;
  double T = 2.0;
  for (int i = 0; i < 100; ++i) {
    const Command& c = loop.step(malformed("t"));
    EXPECT_LE(std::abs(c.delta_cmd), std::abs(delta));
    EXPECT_LE(c.T_cmd, T);
    delta = c.delta_cmd;
    T = c.T_cmd;
  }
  EXPECT_DOUBLE_EQ(delta, 0.0);
  EXPECT_DOUBLE_EQ(T, vehicle.throttle_min);
}

TEST_F(CarLoopTest, MalformedFirstLineStopsFromZero) {
  const Command& c = loop.step(malformed("x"));
  EXPECT_EQ(c.mode, CommandMode::Stop);
  EXPECT_DOUBLE_EQ(c.delta_cmd, 0.0);
  EXPECT_DOUBLE_EQ(c.T_cmd, -0.025 * vehicle.throttle_rate_max);
}

TEST_F(CarLoopTest, MalformedWithReadableTimeKeepsIt) {
  StateMessage m = malformed("vx");
  m.has_time = true;
  m.state.time = 4.5;
  const Command& c = loop.step(m);
  EXPECT_TRUE(c.has_time);
  EXPECT_DOUBLE_EQ(c.t, 4.5);
}

TEST_F(CarLoopTest, OutOfOrderStateGivesStopThenTheStreamResumes) {
  loop.step(state(1.0));
  loop.step(state(1.025));
  const Command stale = loop.step(state(1.0));
  EXPECT_EQ(stale.mode, CommandMode::Stop);
  EXPECT_EQ(loop.lastReason(), StopReason::Stale);
  EXPECT_NE(loop.lastNotice().find("not newer"), std::string::npos);
  EXPECT_EQ(controller.calls, 2);
  EXPECT_EQ(controller.resets, 1);
  EXPECT_EQ(loop.step(state(1.05)).mode, CommandMode::Mpc);
}

TEST_F(CarLoopTest, GapGivesStopForThatMessageOnly) {
  loop.step(state(1.0));
  const Command gap = loop.step(state(1.3));
  EXPECT_EQ(gap.mode, CommandMode::Stop);
  EXPECT_NE(loop.lastNotice().find("300 ms"), std::string::npos) << loop.lastNotice();
  EXPECT_EQ(controller.resets, 1);
  const Command next = loop.step(state(1.325));
  EXPECT_EQ(next.mode, CommandMode::Mpc);
}

TEST_F(CarLoopTest, StaleLimitIsConfigurable) {
  CarLoop strict(vehicle, controller, LoopSettings{0.025, 0.03});
  strict.step(state(0.0));
  EXPECT_EQ(strict.step(state(0.025)).mode, CommandMode::Mpc);
  EXPECT_EQ(strict.step(state(0.075)).mode, CommandMode::Stop);
}

TEST_F(CarLoopTest, FailedQpGivesTheControllersFallback) {
  loop.step(state(0.0));
  controller.behaviour = FakeController::Behaviour::QpFails;
  const Command c = loop.step(state(0.025, 0.0, 0.4));
  EXPECT_EQ(c.mode, CommandMode::Fallback);
  EXPECT_FALSE(c.ok);
  EXPECT_DOUBLE_EQ(c.steer_rate, -0.1);
  // The controller's own target (0.2 + 0.025 after the first step), not the measured 0.4.
  EXPECT_NEAR(c.T_cmd, 0.2 + 0.025 * 1.0 - 0.025 * 2.0, 1e-12);
  EXPECT_FALSE(loop.lastNotice().empty());  // announced once...
  loop.step(state(0.05));
  EXPECT_TRUE(loop.lastNotice().empty());  // ...not every step
  EXPECT_EQ(controller.resets, 0);
  const DeadlineSummary s = loop.stats().summary();
  EXPECT_EQ(s.fallbacks, 2);
  EXPECT_EQ(s.solves, 3);
}

TEST_F(CarLoopTest, ControllerExceptionOrNaNGivesStop) {
  controller.behaviour = FakeController::Behaviour::Throws;
  const Command first = loop.step(state(0.0, 0.2, 0.3));
  EXPECT_EQ(first.mode, CommandMode::Stop);
  EXPECT_EQ(loop.lastReason(), StopReason::ControllerError);
  EXPECT_NE(loop.lastNotice().find("boom"), std::string::npos);
  // Before any command the stop starts from the measured delta and T.
  EXPECT_NEAR(first.delta_cmd, 0.2 - 0.025 * vehicle.steering_rate_max, 1e-12);
  EXPECT_NEAR(first.T_cmd, 0.3 - 0.025 * vehicle.throttle_rate_max, 1e-12);
  controller.behaviour = FakeController::Behaviour::NaN;
  const Command& c = loop.step(state(0.025));
  EXPECT_EQ(c.mode, CommandMode::Stop);
  EXPECT_TRUE(std::isfinite(c.delta_cmd));
  EXPECT_EQ(loop.stats().summary().controller_errors, 2);
}

// A controller without targets, or with a non-finite one, cannot drive a car whose actuators take
// set points: a stop, with the reason, rather than a target made up from the measurement.
TEST_F(CarLoopTest, MissingOrNonFiniteTargetsGiveStop) {
  controller.behaviour = FakeController::Behaviour::NoTargets;
  EXPECT_EQ(loop.step(state(0.0)).mode, CommandMode::Stop);
  EXPECT_EQ(loop.lastReason(), StopReason::ControllerError);
  EXPECT_NE(loop.lastNotice().find("no actuator targets"), std::string::npos) << loop.lastNotice();
  controller.behaviour = FakeController::Behaviour::NaNTarget;
  const Command& c = loop.step(state(0.025));
  EXPECT_EQ(c.mode, CommandMode::Stop);
  EXPECT_NE(loop.lastNotice().find("non-finite actuator target"), std::string::npos);
  EXPECT_TRUE(std::isfinite(c.delta_cmd));
}

TEST_F(CarLoopTest, StatisticsCountEverything) {
  loop.step(state(0.0));
  loop.step(malformed("x"));
  loop.step(state(0.025));
  loop.step(state(0.01));
  loop.step(state(0.5));
  const DeadlineSummary s = loop.stats().summary();
  EXPECT_EQ(s.steps, 5);
  EXPECT_EQ(s.mpc, 2);
  EXPECT_EQ(s.stops, 3);
  EXPECT_EQ(s.malformed, 1);
  EXPECT_EQ(s.stale, 2);
  EXPECT_DOUBLE_EQ(s.deadline_ms, 25.0);
}

}  // namespace
}  // namespace pitwall::car
