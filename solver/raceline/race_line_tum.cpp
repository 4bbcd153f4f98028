// TUM traj_race_cl.csv reader (layout in race_line_file.hpp).
#include <charconv>
#include <cmath>
#include <optional>
#include <string>

#include "solver/raceline/race_line_error.hpp"
#include "solver/raceline/race_line_formats.hpp"
#include "solver/track/delimited_text.hpp"
#include "solver/track/periodic_coordinate.hpp"

namespace pitwall {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kColumns = 7;
constexpr const char* kColumnNames[kColumns] = {"s_m",         "x_m",    "y_m",    "psi_rad",
                                                "kappa_radpm", "vx_mps", "ax_mps2"};
// A last row closer than this to the first is the TUM repetition of the start point.
constexpr double kRepeatDistance = 1e-3;  // [m]

std::optional<double> toNumber(std::string_view field) {
  double value = 0.0;
  const char* begin = field.data();
  const char* end = begin + field.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || begin == end) return std::nullopt;
  return value;
}

// TUM measures heading from north (+y); ours from +x.
double fromTumHeading(double psi_tum) {
  return wrapAngle(psi_tum + 0.5 * kPi);
}

// "# pitwall LTO race line, lap time 21.34 s": the LTO's own lap time, kept when present.
std::optional<double> lapTimeComment(const DelimitedLine& line) {
  for (std::string_view field : line.fields) {
    const std::size_t at = field.find("lap time ");
    if (at == std::string_view::npos) continue;
    std::string_view rest = field.substr(at + 9);
    const std::size_t space = rest.find(' ');
    if (const auto value = toNumber(rest.substr(0, space))) return value;
  }
  return std::nullopt;
}

// A header without '#' ("s_m;x_m;...") can only come before the first data row; later a
// non-numeric row is a data error and is reported as such.
bool isHeader(const DelimitedLine& line, bool seen_data) {
  return !seen_data && !line.fields.empty() && !toNumber(line.fields[0]);
}

void rejectForeignHeader(const DelimitedLine& line) {
  for (std::string_view field : line.fields) {
    if (field == "s_line_m" || field == "n_m") {
      throw RaceLineError("line " + std::to_string(line.number) +
                              ": this is the full CSV export of `pitwall lto --format csv`; "
                              "export the race line with --format tum or --format json",
                          line.number);
    }
  }
}

}  // namespace

RaceLine parseTumRaceLine(std::string_view content) {
  RaceLine result;
  std::vector<int> lines;
  std::optional<double> lap_time;
  for (const DelimitedLine& line : splitDelimitedLines(content)) {
    if (line.is_comment || isHeader(line, !result.s.empty())) {
      rejectForeignHeader(line);
      if (!lap_time) lap_time = lapTimeComment(line);
      if (line.is_comment && !line.fields.empty()) {
        // The fields are views into the content: from the first to the end of the last is the
        // comment's text, split at its ';'.
        const char* begin = line.fields.front().data();
        const char* end = line.fields.back().data() + line.fields.back().size();
        const std::string_view text(begin, static_cast<std::size_t>(end - begin));
        if (!result.corridor) result.corridor = parseCorridorComment(text);
        if (!result.model) result.model = parseModelComment(text);
      }
      continue;
    }
    if (line.fields.size() != kColumns) {
      throw RaceLineError("line " + std::to_string(line.number) +
                              ": expected 7 fields (s_m; x_m; "
                              "y_m; psi_rad; kappa_radpm; vx_mps; ax_mps2), got " +
                              std::to_string(line.fields.size()),
                          line.number);
    }
    double values[kColumns];
    for (std::size_t c = 0; c < kColumns; ++c) {
      const auto value = toNumber(line.fields[c]);
      if (!value) {
        throw RaceLineError("line " + std::to_string(line.number) + ", column " +
                                std::to_string(c + 1) + " (" + kColumnNames[c] + "): '" +
                                std::string(line.fields[c]) + "' is not a number",
                            line.number);
      }
      values[c] = *value;
    }
    result.s.push_back(values[0]);
    result.x.push_back(values[1]);
    result.y.push_back(values[2]);
    result.psi.push_back(fromTumHeading(values[3]));
    result.kappa.push_back(values[4]);
    result.vx.push_back(values[5]);
    result.ax.push_back(values[6]);
    lines.push_back(line.number);
  }
  const std::size_t count = result.s.size();
  if (count >= 2 && std::hypot(result.x.back() - result.x.front(),
                               result.y.back() - result.y.front()) <= kRepeatDistance) {
    result.length_m = result.s.back();
    for (std::vector<double>* column :
         {&result.s, &result.x, &result.y, &result.psi, &result.kappa, &result.vx, &result.ax}) {
      column->pop_back();
    }
    lines.pop_back();
  } else if (count >= 1) {
    result.length_m = result.s.back() + std::hypot(result.x.front() - result.x.back(),
                                                   result.y.front() - result.y.back());
  }
  if (!result.s.empty() && std::isfinite(result.s.front())) {
    const double s0 = result.s.front();
    for (double& s : result.s) s -= s0;
    result.length_m -= s0;
  }
  // The lap time is only trusted once the profile is valid, so validate before computing it.
  result.lap_time_s = 0.0;
  validateRaceLine(result, lines);
  result.lap_time_s =
      lap_time && std::isfinite(*lap_time) && *lap_time > 0.0 ? *lap_time : profileLapTime(result);
  return result;
}

}  // namespace pitwall
