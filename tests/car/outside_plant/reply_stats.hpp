#pragma once

// What the outside plant records of the controller's replies: how many of each mode, how long
// each reply took (wall time from writing the state to reading the command, and the controller's
// own solve_ms), and the zigzag of the commands: the RMS of the second difference from period to
// period, d_k = c_{k+1} - 2 c_k + c_{k-1} (a command that flips by +-a every period has 4a; a
// smooth ramp has 0).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/car/outside_plant/actuators.hpp"

namespace outside {

class ReplyStats {
 public:
  void add(const Command& c, const std::string& mode, double solve_ms, double reply_ms);
  double steeringZigzag() const;
  double throttleZigzag() const;
  // Adds modes, timing and zigzag members to `out`.
  void write(nlohmann::ordered_json& out) const;

 private:
  std::vector<double> delta_cmd_, T_cmd_, solve_ms_, reply_ms_;
  int mpc_ = 0, fallback_ = 0, stop_ = 0, other_ = 0;
  long first_fallback_ = -1;
  long last_fallback_ = -1;
};

}  // namespace outside
