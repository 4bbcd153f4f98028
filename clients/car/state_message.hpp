#pragma once

// One state estimate as the car's estimator sends it (docs/car.md, "Input"): a single JSON object
// on one line with the numeric fields t, x, y, psi, vx, vy, r, delta, T. Parsing never throws:
// every problem is reported in the result, naming the field at fault, so the caller can answer
// with a defined safe command.

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include "solver/sim/car_state.hpp"

namespace pitwall::car {

// The required fields, in the order the protocol documents them.
inline constexpr std::array<const char*, 9> kStateFields = {"t",  "x", "y",     "psi", "vx",
                                                            "vy", "r", "delta", "T"};

// Longer lines are refused before any parsing (a runaway sender cannot make us parse megabytes).
inline constexpr std::size_t kMaxStateLineBytes = 4096;

struct StateMessage {
  bool ok = false;
  CarState state;         // every field valid when ok; otherwise the fields read so far
  bool has_time = false;  // "t" was a finite number, even if another field is bad
  std::string field;      // the field at fault; empty when the line as a whole is bad
  std::string error;      // what is wrong, for the operator (stderr)
};

// Parses one line (without its newline; a trailing '\r' is tolerated). Refuses: an empty or
// over-long line, invalid JSON, anything but an object, a duplicated key, a missing required field,
// a value that is not a JSON number (string, bool, null, array, object), and numbers that do not
// fit a double. Unknown extra keys are ignored.
StateMessage parseStateMessage(std::string_view line);

// Checks a state assembled by another reader (the CSV replay): every field finite. On failure sets
// ok = false, field and error. `has_time` is set from state.time.
void validateState(StateMessage& message);

}  // namespace pitwall::car
