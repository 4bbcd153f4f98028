#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace pitwall::car {

// mpc-curv --track TRACK --raceline FILE [--vehicle FILE] [--reference raceline|centerline]
//          [--horizon N] [--no-terminal] [--settings car|paper] [--actuator targets|rates]
//          [--model car|paper] [--grip-scale G] [--[no-]grip-observer]
//          [--stale-ms MS] [--replay LOG] [--stats-every K]
//          [--realtime PRIORITY] [--cpu N]
struct CarOptions {
  std::string track;
  std::string raceline;
  std::string vehicle;  // empty: the default car
  std::string reference = "raceline";
  int horizon = 40;
  bool terminal = true;
  // car: withCarSettings (delay compensation, margin, wheel inertia, steering lag, steering
  // weight), as validated on the full plant; paper: the paper's controller, for its model.
  std::string settings = "car";
  // How the car takes the command: targets (delta_cmd, T_cmd as set points) or rates its ECU
  // integrates. Both get the same commands; the controller's delay compensation models the
  // steering lag on the one the car uses (docs/car.md).
  std::string actuator = "targets";
  // The equations the controller predicts with (docs/vehicle.md "Models"): paper, the paper's
  // model, or car, the vehicle file's whole car. Independent of --settings, which chooses how
  // the controller treats a car that is not its model.
  std::string model = "car";
  // The grip the controller believes the car has, relative to its vehicle file
  // (MpcOptions::grip_scale).
  double grip_scale = 1.0;
  // Learn the grip while driving (MpcOptions::grip_observer): "on" (--grip-observer), "off"
  // (--no-grip-observer), or "" for the model's default (on with car, off with paper).
  std::string grip_observer;
  double stale_ms = 100.0;
  std::string replay;         // empty: live on stdin
  long long stats_every = 0;  // 0: statistics only at the end
  int realtime_priority = 0;  // SCHED_FIFO priority, 1-99 (realtime.hpp); 0: the normal scheduler
  int cpu = -1;               // the only core it runs on; -1: any
  bool help = false;
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws UsageError naming the option at fault.
CarOptions parseCarOptions(const std::vector<std::string>& args);

extern const char* const kCarUsage;

}  // namespace pitwall::car
