#include "solver/raceline/race_line.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "solver/lto/lto_result.hpp"
#include "solver/raceline/race_line_error.hpp"

namespace pitwall {
namespace {

std::optional<int> lineOf(const std::vector<int>& lines, std::size_t index) {
  if (index < lines.size()) return lines[index];
  return std::nullopt;
}

std::string where(const std::vector<int>& lines, std::size_t index) {
  std::string text = "point " + std::to_string(index);
  if (const auto line = lineOf(lines, index)) text += " (line " + std::to_string(*line) + ")";
  return text;
}

RaceLineError pointError(const std::vector<int>& lines, std::size_t index,
                         const std::string& what) {
  return RaceLineError("race line " + where(lines, index) + ": " + what, lineOf(lines, index),
                       static_cast<int>(index));
}

}  // namespace

RaceLine raceLineFromResult(const LtoResult& result) {
  RaceLine line;
  const std::size_t count = result.points.size();
  for (std::vector<double>* column :
       {&line.s, &line.x, &line.y, &line.psi, &line.kappa, &line.vx, &line.ax}) {
    column->reserve(count);
  }
  for (const RaceLinePoint& p : result.points) {
    line.s.push_back(p.s_line);
    line.x.push_back(p.x);
    line.y.push_back(p.y);
    line.psi.push_back(p.psi);
    line.kappa.push_back(p.kappa);
    line.vx.push_back(p.vx);
    line.ax.push_back(p.ax);
  }
  if (count > 0) {
    // Same closing length as the TUM export writes on its repeated last row.
    line.length_m =
        result.points.back().s_line + std::hypot(result.points.front().x - line.x.back(),
                                                 result.points.front().y - line.y.back());
  }
  line.lap_time_s = result.lap_time_s;
  line.corridor = result.corridor;
  line.model = result.model;
  validateRaceLine(line);
  return line;
}

void validateRaceLine(const RaceLine& line, const std::vector<int>& lines) {
  const std::size_t count = line.s.size();
  for (const std::vector<double>* column :
       {&line.x, &line.y, &line.psi, &line.kappa, &line.vx, &line.ax}) {
    if (column->size() != count) {
      throw RaceLineError("race line columns differ in length (" + std::to_string(count) +
                          " values of s, " + std::to_string(column->size()) + " of another)");
    }
  }
  if (count < kMinRaceLinePoints) {
    throw RaceLineError("race line has " + std::to_string(count) + " points; at least " +
                        std::to_string(kMinRaceLinePoints) + " are needed");
  }
  static const char* const kNames[] = {"s", "x", "y", "psi", "kappa", "vx", "ax"};
  const std::vector<double>* const columns[] = {&line.s,     &line.x,  &line.y, &line.psi,
                                                &line.kappa, &line.vx, &line.ax};
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t c = 0; c < 7; ++c) {
      if (!std::isfinite((*columns[c])[i])) {
        throw pointError(lines, i, std::string(kNames[c]) + " is NaN or infinite");
      }
    }
    if (!(line.vx[i] > 0.0)) {
      throw pointError(lines, i, "vx = " + std::to_string(line.vx[i]) + " m/s; must be > 0");
    }
    if (i > 0 && !(line.s[i] > line.s[i - 1])) {
      throw pointError(lines, i,
                       "s = " + std::to_string(line.s[i]) + " m does not increase (previous " +
                           std::to_string(line.s[i - 1]) + " m)");
    }
  }
  if (std::abs(line.s[0]) > 1e-6) {
    throw pointError(lines, 0, "s = " + std::to_string(line.s[0]) + " m; the line must start at 0");
  }
  if (!std::isfinite(line.length_m) || !(line.length_m > line.s.back())) {
    throw RaceLineError("race line length " + std::to_string(line.length_m) +
                        " m must exceed the last s = " + std::to_string(line.s.back()) + " m");
  }
  if (!std::isfinite(line.lap_time_s) || line.lap_time_s < 0.0) {
    throw RaceLineError("race line lap time " + std::to_string(line.lap_time_s) +
                        " s is not a finite non-negative number");
  }
}

double profileLapTime(const RaceLine& line) {
  const std::size_t count = line.s.size();
  double time = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t next = (i + 1) % count;
    const double ds = (next == 0 ? line.length_m : line.s[next]) - line.s[i];
    time += 2.0 * ds / (line.vx[i] + line.vx[next]);
  }
  return time;
}

}  // namespace pitwall
