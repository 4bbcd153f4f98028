#pragma once

// Deadline statistics of a run (docs/car.md, "Statistics"): every command is a step; steps in
// which the controller ran (mode mpc or fallback) contribute a solve time. A deadline miss is a
// solve longer than the control period.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "clients/car/command_message.hpp"

namespace pitwall::car {

enum class StopReason { None, Malformed, Stale, ControllerError };

struct DeadlineSummary {
  long long steps = 0;
  long long solves = 0;
  std::optional<double> median_ms;  // empty when there was no solve
  std::optional<double> p99_ms;
  std::optional<double> max_ms;
  double deadline_ms = 0.0;
  long long deadline_misses = 0;
  long long mpc = 0;
  long long fallbacks = 0;
  long long stops = 0;
  long long malformed = 0;
  long long stale = 0;
  long long controller_errors = 0;
};

class DeadlineStats {
 public:
  // reserve: solve times stored without reallocating (one hour at 40 Hz is 144000).
  explicit DeadlineStats(double deadline_ms, std::size_t reserve = 1 << 18);

  void add(const Command& command, StopReason reason);
  // median: mean of the two middle values for an even count; p99: nearest rank (the
  // ceil(0.99 n)-th smallest); max: largest.
  DeadlineSummary summary() const;
  // {"event":"deadline_stats","steps":..,"solves":..,"solve_ms":{"median":..,"p99":..,"max":..},
  //  "deadline_ms":..,"deadline_misses":..,"mpc":..,"fallbacks":..,"stops":..,"malformed":..,
  //  "stale":..,"controller_errors":..}; absent values are null.
  std::string toJson() const;

 private:
  double deadline_ms_;
  std::vector<double> solve_ms_;
  DeadlineSummary counts_;
};

std::string toJson(const DeadlineSummary& summary);

}  // namespace pitwall::car
