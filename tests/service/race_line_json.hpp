#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace pitwall::testing {

// A race-line JSON as the worker stores it (solver/lto/race_line_export.cpp): a car at `speed`
// on the centre line of a track of `length_m`, a point every metre, so its lap time is
// length / speed and its time at s is s / speed.
inline std::string constantSpeedRaceLineJson(double length_m, double speed) {
  nlohmann::json points = nlohmann::json::array();
  for (double s = 0.0; s < length_m; s += 1.0) {
    points.push_back({{"s", s},
                      {"time", s / speed},
                      {"vx", speed},
                      {"vy", 0.0},
                      {"r", 0.0},
                      {"delta", 0.0},
                      {"T", 0.1},
                      {"n", 0.0},
                      {"ax", 0.0},
                      {"ay", 0.0},
                      {"x", s},
                      {"y", 0.0}});
  }
  return nlohmann::json{
      {"lap_time_s", length_m / speed}, {"track_length_m", length_m}, {"points", points}}
      .dump();
}

}  // namespace pitwall::testing
