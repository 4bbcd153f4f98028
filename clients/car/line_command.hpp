#pragma once

// The one command message of the car protocol besides the states (docs/car.md, "Loading a new
// race line"): {"type": "load_line", "path": "..."} asks for the race line in that file to be
// followed from the next state on. Any other line is a state (a state may carry other extra keys,
// "type" with another value among them).

#include <optional>
#include <string>
#include <string_view>

namespace pitwall::car {

inline constexpr std::size_t kMaxLinePathBytes = 1024;

struct LoadLineRequest {
  std::string path;   // set when ok
  std::string error;  // what is wrong with the request; empty when ok
  bool ok() const { return error.empty(); }
};

// nullopt: not a load_line message (parse it as a state). Otherwise the request, or the reason it
// cannot be served: "path" missing, not a string, empty, longer than kMaxLinePathBytes or with a
// NUL byte.
std::optional<LoadLineRequest> parseLineCommand(std::string_view line);

}  // namespace pitwall::car
