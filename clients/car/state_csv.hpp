#pragma once

// The closed-loop simulator's CSV log as a replay source (docs/car.md, "Replay"): a header line
// naming the columns, then one row per step. Columns are found by name, ours or the simulator's
// with units: t|time|time_s, x|x_m, y|y_m, psi|psi_rad, vx|vx_mps, vy|vy_mps, r|r_radps,
// delta|delta_rad, T; others are ignored. A log without psi but with s|s_m and mu|mu_rad (the
// simulator's, curvilinear on the track's centre line) gets psi = heading(s) + mu from the
// function given.

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "clients/car/state_message.hpp"

namespace pitwall::car {

class StateCsv {
 public:
  using HeadingAt = std::function<double(double s)>;

  // Recognises a header: ',' or ';' separated names including time/t, x and y. Returns nothing
  // when `line` is not such a header (e.g. it is an NDJSON state).
  static std::optional<StateCsv> fromHeader(std::string_view line);

  // Whether psi is derived from s and mu (then headingAt must be set before parsing).
  bool derivesPsi() const { return derive_psi_; }
  // The names of required columns the header lacks (empty: usable).
  const std::vector<std::string>& missingColumns() const { return missing_; }
  void setHeadingAt(HeadingAt heading) { heading_ = std::move(heading); }

  // One row as a state message: cells that are missing, empty or not numbers make it malformed
  // and are named by their column.
  StateMessage parse(std::string_view line) const;

 private:
  char separator_ = ',';
  std::vector<int> column_;  // per kStateFields entry, -1 when derived
  int s_column_ = -1;
  int mu_column_ = -1;
  bool derive_psi_ = false;
  std::vector<std::string> missing_;
  HeadingAt heading_;
};

}  // namespace pitwall::car
