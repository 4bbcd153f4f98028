#pragma once

// The car binary's per-message logic, apart from any I/O so it can be tested with a fake
// controller: one input message in, one command out (docs/car.md, "Safe behaviour").
//   well-formed and fresh  -> the controller's rates and targets: mode "mpc" (ok) or "fallback"
//                             (its own safe command after a failed QP, ok = false);
//   malformed              -> mode "stop", the controller is reset;
//   stale (out of order or gap > limit) -> mode "stop", the controller is reset;
//   controller throws, returns a non-finite rate or target, or no targets -> mode "stop", the
//                             controller is reset.
// A stop steers back towards 0 and ramps T to throttle_min at the full rates, starting from the
// last command sent (the actuators' targets), so consecutive stops form one ramp; before any
// command it starts from the message's delta/T when readable, else from 0. The commanded delta/T
// always stay in the boxes.

#include <string>

#include "clients/car/command_message.hpp"
#include "clients/car/deadline_stats.hpp"
#include "clients/car/stale_guard.hpp"
#include "clients/car/state_message.hpp"
#include "solver/sim/controller.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall::car {

struct LoopSettings {
  double dt = 0.025;       // control period [s]: command integration and the deadline
  double stale_s = 0.100;  // largest allowed gap between consecutive state times [s]
};

class CarLoop {
 public:
  // The controller must outlive the loop.
  CarLoop(const VehicleParams& vehicle, Controller& controller, const LoopSettings& settings);

  // Answers one input line, parsed or not. Never throws for any message content.
  const Command& step(const StateMessage& message);
  // An input line that is no state (a command message, answered by the caller): it takes the
  // next seq, which is returned, and changes nothing else.
  long long countOtherLine() { return ++seq_; }
  // The seq of the last input line answered (0 before the first).
  long long seq() const { return seq_; }

  // What the last step has to say to the operator (empty: nothing): the reason for a stop, or the
  // start of a run of fallback commands.
  const std::string& lastNotice() const { return notice_; }
  StopReason lastReason() const { return reason_; }
  const DeadlineStats& stats() const { return stats_; }

 private:
  void control(const CarState& state);
  void stop(const CarState* measured);

  VehicleParams vehicle_;
  Controller& controller_;
  LoopSettings settings_;
  StaleGuard guard_;
  DeadlineStats stats_;
  Command command_;
  bool has_command_ = false;
  double last_delta_cmd_ = 0.0;
  double last_T_cmd_ = 0.0;
  CommandMode last_mode_ = CommandMode::Mpc;
  long long seq_ = 0;
  StopReason reason_ = StopReason::None;
  std::string notice_;
};

}  // namespace pitwall::car
