#pragma once

// The corridor a car is planned in, at every level (DESIGN.md, "one car"): its outline (length x
// width about the CoG) kept edge_margin inside the track edges. The LTO plans its race line in
// it, MPC-Curv keeps it, and a race-line file records the one it was planned in so that the car
// binary can tell a line planned for another car or margin.

#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

struct Corridor {
  double car_width_m = 0.0;
  double car_length_m = 0.0;
  double edge_margin_m = 0.0;
};

Corridor corridorOf(const VehicleParams& vehicle);
// The narrowest track the corridor fits: the car's width and a margin on either side [m].
inline double corridorWidth(const Corridor& c) {
  return c.car_width_m + 2.0 * c.edge_margin_m;
}
// The same corridor to a micrometre (a file round trip keeps 9 significant digits).
bool sameCorridor(const Corridor& a, const Corridor& b);
// "car width 1.5 m, length 2.9 m, edge margin 0.1 m"
std::string describeCorridor(const Corridor& c);

// Why a race line recorded with `line` (nullopt: the file records none) does not match the
// corridor a controller keeps, in one sentence for an operator; nullopt when they agree.
std::optional<std::string> corridorMismatch(const std::optional<Corridor>& line,
                                            const Corridor& controller);

// The TUM race-line comment line that records it, without the leading "# ":
// "corridor: car_width_m 1.5; car_length_m 2.9; edge_margin_m 0.1".
std::string corridorComment(const Corridor& c);
// The corridor of such a comment (any leading '#' and spaces allowed); nullopt for any other line.
std::optional<Corridor> parseCorridorComment(std::string_view line);

// The race-line JSON member {"car_width_m": .., "car_length_m": .., "edge_margin_m": ..}; the
// reader throws std::invalid_argument naming the member that is missing or not a number.
nlohmann::json corridorToJson(const Corridor& c);
Corridor corridorFromJson(const nlohmann::json& j);

}  // namespace pitwall
