#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "solver/sim/sim_result.hpp"

namespace pitwall {

// A log of a driven run in the simulator's log format (writeSimLogCsv, docs/sim.md): what a sim
// job stores, and what a car's own log is converted to for the lap analysis. One row per
// control step, in time order.
struct DrivenLog {
  std::vector<SimLogRow> rows;
  bool has_solve_time = false;  // the controller's solve times are logged (a sim always has them)
  bool has_position = false;    // x_m, y_m
};

// A log that cannot be read: what is wrong and where (the file's line, the column's name).
class DrivenLogError : public std::runtime_error {
 public:
  DrivenLogError(const std::string& message, std::optional<int> line = std::nullopt)
      : std::runtime_error(message), line_(line) {}
  std::optional<int> line() const noexcept { return line_; }

 private:
  std::optional<int> line_;
};

// The columns a log must have; the others of the simulator's format are optional.
inline constexpr const char* kDrivenLogRequiredColumns[] = {
    "time_s", "s_m", "n_m", "vx_mps", "vy_mps", "r_radps", "delta_rad", "T"};

// Reads a log: a header row naming the columns (any order, ',' or ';', '#' comments, CRLF), then
// one row per step with a finite number in every named column, times strictly increasing, s in
// [0, length) when `length_m` is given. At most `max_rows` rows.
DrivenLog parseDrivenLog(std::string_view csv, std::optional<double> length_m = std::nullopt,
                         std::size_t max_rows = 400000);

}  // namespace pitwall
