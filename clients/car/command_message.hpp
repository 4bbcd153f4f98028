#pragma once

// The command the car binary writes for every input line (docs/car.md, "Output"), how it is
// derived from the controller's rates, the safe stop command, and its one-line JSON form.

#include <cstddef>
#include <string>

#include "solver/model/model_state.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall::car {

enum class CommandMode { Mpc, Fallback, Stop };

const char* toString(CommandMode mode);

struct Command {
  bool has_time = false;  // false: the input gave no usable t, written as null
  double t = 0.0;         // the answered state's t [s]
  long long seq = 0;      // 1-based number of the input line answered
  double delta_cmd = 0.0; // steering angle to reach by the end of the period [rad]: the target
  double T_cmd = 0.0;     // driver command to reach by the end of the period [-]: the target
  double steer_rate = 0.0;     // [rad/s], within the rate box
  double throttle_rate = 0.0;  // [1/s], within the rate box
  bool ok = false;
  CommandMode mode = CommandMode::Stop;
  double solve_ms = 0.0;  // controller time (0 for stop)
  int qp_iterations = 0;
};

// The controller's rates and targets, clamped to the rate and input boxes. Fills delta_cmd,
// T_cmd, steer_rate, throttle_rate.
void setCommand(const VehicleParams& vehicle, const Input& rates, double delta_target,
                double T_target, Command& command);

// The rates clamped to the rate boxes, then delta/T integrated over dt and clamped to the input
// boxes (the stop ramp, from the previous command's targets). Fills the same fields.
void integrateCommand(const VehicleParams& vehicle, double delta, double T, const Input& rates,
                      double dt, Command& command);

// The safe stop: steering back towards 0 and T down towards throttle_min, both at the largest
// rate that does not overshoot in one period (the full rate until within one step).
Input stopRates(const VehicleParams& vehicle, double delta, double T, double dt);

// Writes the command as one JSON object plus '\n' into buf (no allocation). Returns the length
// written, or 0 if the buffer is too small (kCommandBufferBytes always suffices). Non-finite
// numbers (never produced by the loop) are written as null, so the line always stays valid JSON.
inline constexpr std::size_t kCommandBufferBytes = 512;
std::size_t formatCommand(const Command& command, char* buf, std::size_t size);
std::string formatCommand(const Command& command);

}  // namespace pitwall::car
