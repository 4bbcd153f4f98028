#include "solver/vehicle/corridor.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace pitwall {
namespace {

constexpr std::string_view kPrefix = "corridor:";
constexpr double kSameWithin = 1e-6;  // [m]

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// The value after `key` in text, if the key is there and a number follows.
std::optional<double> valueAfter(std::string_view text, std::string_view key) {
  const std::size_t at = text.find(key);
  if (at == std::string_view::npos) return std::nullopt;
  const std::string rest(text.substr(at + key.size()));
  const char* begin = rest.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

Corridor corridorOf(const VehicleParams& v) {
  return {v.car_width, v.car_length, v.edge_margin};
}

bool sameCorridor(const Corridor& a, const Corridor& b) {
  return std::abs(a.car_width_m - b.car_width_m) <= kSameWithin &&
         std::abs(a.car_length_m - b.car_length_m) <= kSameWithin &&
         std::abs(a.edge_margin_m - b.edge_margin_m) <= kSameWithin;
}

std::string describeCorridor(const Corridor& c) {
  return "car width " + number(c.car_width_m) + " m, length " + number(c.car_length_m) +
         " m, edge margin " + number(c.edge_margin_m) + " m";
}

std::optional<std::string> corridorMismatch(const std::optional<Corridor>& line,
                                            const Corridor& controller) {
  if (!line) {
    return "the race line records no corridor (an older export?); this controller keeps " +
           describeCorridor(controller) + ": re-export it with pitwall lto";
  }
  if (sameCorridor(*line, controller)) return std::nullopt;
  return "the race line was planned in a corridor of " + describeCorridor(*line) +
         ", this controller keeps " + describeCorridor(controller) +
         ": where the line runs outside the controller's corridor the car rides its bound";
}

std::string corridorComment(const Corridor& c) {
  return std::string(kPrefix) + " car_width_m " + number(c.car_width_m) + "; car_length_m " +
         number(c.car_length_m) + "; edge_margin_m " + number(c.edge_margin_m);
}

std::optional<Corridor> parseCorridorComment(std::string_view line) {
  const std::size_t start = line.find_first_not_of("# \t");
  if (start == std::string_view::npos || line.substr(start, kPrefix.size()) != kPrefix) {
    return std::nullopt;
  }
  const std::string_view body = line.substr(start + kPrefix.size());
  const auto width = valueAfter(body, "car_width_m ");
  const auto length = valueAfter(body, "car_length_m ");
  const auto margin = valueAfter(body, "edge_margin_m ");
  if (!width || !length || !margin) return std::nullopt;
  return Corridor{*width, *length, *margin};
}

nlohmann::json corridorToJson(const Corridor& c) {
  return {{"car_width_m", c.car_width_m},
          {"car_length_m", c.car_length_m},
          {"edge_margin_m", c.edge_margin_m}};
}

Corridor corridorFromJson(const nlohmann::json& j) {
  const auto get = [&j](const char* key) {
    if (!j.is_object() || !j.contains(key) || !j.at(key).is_number()) {
      throw std::invalid_argument(std::string("corridor.") + key + " is missing or not a number");
    }
    return j.at(key).get<double>();
  };
  return {get("car_width_m"), get("car_length_m"), get("edge_margin_m")};
}

}  // namespace pitwall
