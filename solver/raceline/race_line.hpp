#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "solver/vehicle/corridor.hpp"
#include "solver/vehicle/model_kind.hpp"

namespace pitwall {

struct LtoResult;

// A race line as a deployed car needs it: the driven path and its speed profile, one entry per
// point, in driving order. The loop is closed implicitly: the last point does not repeat the
// first, and length_m is the arc length of the whole loop including the closing segment.
struct RaceLine {
  std::vector<double> s;      // arc length along the line, s[0] = 0, strictly increasing [m]
  std::vector<double> x;      // [m]
  std::vector<double> y;      // [m]
  std::vector<double> psi;    // heading, atan2 convention (0 = +x) [rad]
  std::vector<double> kappa;  // curvature, positive = left turn [1/m]
  std::vector<double> vx;     // longitudinal speed [m/s], > 0
  std::vector<double> ax;     // longitudinal acceleration as the source gives it [m/s^2]
  double lap_time_s = 0.0;
  double length_m = 0.0;
  // The corridor the line was planned in, when the file records it (files of older exports do
  // not): a controller that keeps another one rides its bound where the line does not.
  std::optional<Corridor> corridor;
  // The model the line was planned with (`# model: car`, JSON "model"), when the file says.
  std::optional<ModelKind> model;

  std::size_t size() const { return s.size(); }
};

// The race line of a solved LTO: s is the arc length along the driven line (s_line), ax the
// body-frame acceleration of the model. Throws RaceLineError when the result fails validate().
RaceLine raceLineFromResult(const LtoResult& result);

// Checks what every consumer relies on: equal column sizes, at least kMinRaceLinePoints points,
// finite values, s strictly increasing from 0, vx > 0, length_m beyond the last s. `lines`
// (may be empty) gives the file line of each point for the messages. Throws RaceLineError.
void validateRaceLine(const RaceLine& line, const std::vector<int>& lines = {});

// The lap time of the speed profile: sum of segment length / mean segment speed over the loop.
double profileLapTime(const RaceLine& line);

constexpr std::size_t kMinRaceLinePoints = 10;

}  // namespace pitwall
