#include "clients/car/car_loop.hpp"

#include <cmath>
#include <cstdio>
#include <exception>

namespace pitwall::car {
namespace {

std::string number(double v, const char* format = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

CarLoop::CarLoop(const VehicleParams& vehicle, Controller& controller,
                 const LoopSettings& settings)
    : vehicle_(vehicle),
      controller_(controller),
      settings_(settings),
      guard_(settings.stale_s),
      stats_(settings.dt * 1000.0) {
  notice_.reserve(512);
}

const Command& CarLoop::step(const StateMessage& message) {
  command_ = Command{};
  command_.seq = ++seq_;
  command_.has_time = message.has_time;
  command_.t = message.state.time;
  reason_ = StopReason::None;
  notice_.clear();

  if (!message.ok) {
    reason_ = StopReason::Malformed;
    notice_ = "malformed state";
    if (!message.field.empty()) notice_ += " (field '" + message.field + "')";
    notice_ += ": " + message.error;
    stop(nullptr);
  } else {
    const std::optional<double> newest = guard_.newest();
    double gap = 0.0;
    const Staleness verdict = guard_.check(message.state.time, gap);
    if (verdict == Staleness::OutOfOrder) {
      reason_ = StopReason::Stale;
      notice_ = "stale state: t = " + number(message.state.time, "%.9g") +
                " s is not newer than the newest t = " + number(*newest, "%.9g") + " s";
      stop(nullptr);
    } else if (verdict == Staleness::Gap) {
      reason_ = StopReason::Stale;
      notice_ = "stale state: " + number(gap * 1000.0) + " ms since the previous state (limit " +
                number(settings_.stale_s * 1000.0) + " ms)";
      stop(nullptr);
    } else {
      control(message.state);
    }
  }

  has_command_ = true;
  last_delta_cmd_ = command_.delta_cmd;
  last_T_cmd_ = command_.T_cmd;
  last_mode_ = command_.mode;
  stats_.add(command_, reason_);
  return command_;
}

void CarLoop::control(const CarState& state) {
  ControlOutput out;
  try {
    out = controller_.control(state);
  } catch (const std::exception& e) {
    reason_ = StopReason::ControllerError;
    notice_ = std::string("controller error: ") + e.what();
    stop(&state);
    return;
  }
  if (!std::isfinite(out.u.steer_rate) || !std::isfinite(out.u.throttle_rate)) {
    reason_ = StopReason::ControllerError;
    notice_ = "controller error: non-finite input rate";
    stop(&state);
    return;
  }
  if (!out.has_targets || !std::isfinite(out.delta_target) || !std::isfinite(out.T_target)) {
    reason_ = StopReason::ControllerError;
    notice_ = out.has_targets ? "controller error: non-finite actuator target"
                              : "controller error: no actuator targets";
    stop(&state);
    return;
  }
  command_.mode = out.ok ? CommandMode::Mpc : CommandMode::Fallback;
  command_.ok = out.ok;
  command_.solve_ms = std::isfinite(out.solve_time_s) ? out.solve_time_s * 1000.0 : 0.0;
  command_.qp_iterations = out.iterations;
  // The controller's own targets: a target rebuilt from the measured angle (delta + dt rate)
  // never leads a lagging steering motor (docs/car.md).
  setCommand(vehicle_, out.u, out.delta_target, out.T_target, command_);
  if (command_.mode == CommandMode::Fallback && last_mode_ != CommandMode::Fallback) {
    notice_ = "MPC QP failed: the controller's fallback command until it recovers";
  }
}

void CarLoop::stop(const CarState* measured) {
  // Continue from the actuators' targets (the last command), so that consecutive stops form one
  // monotone ramp; before any command, from the measured state if there is one.
  double delta = 0.0;
  double T = 0.0;
  if (has_command_) {
    delta = last_delta_cmd_;
    T = last_T_cmd_;
  } else if (measured != nullptr) {
    delta = measured->delta;
    T = measured->T;
  }
  // Forget warm starts: whatever comes next is a jump for the MPC.
  try {
    controller_.reset();
  } catch (const std::exception& e) {
    notice_ += std::string("; reset failed: ") + e.what();
  }
  command_.mode = CommandMode::Stop;
  command_.ok = false;
  command_.solve_ms = 0.0;
  command_.qp_iterations = 0;
  integrateCommand(vehicle_, delta, T, stopRates(vehicle_, delta, T, settings_.dt), settings_.dt,
                   command_);
}

}  // namespace pitwall::car
