// Reader of the JSON that `pitwall lto --format json` writes (solver/lto/race_line_export.cpp).
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "solver/json/json_depth.hpp"
#include "solver/raceline/race_line_error.hpp"
#include "solver/raceline/race_line_formats.hpp"

namespace pitwall {
namespace {

double numberField(const nlohmann::json& point, const char* key, std::size_t index,
                   bool required = true) {
  const auto it = point.find(key);
  if (it == point.end()) {
    if (!required) return 0.0;
    throw RaceLineError(
        "race line point " + std::to_string(index) + ": field \"" + key + "\" is missing",
        std::nullopt, static_cast<int>(index));
  }
  if (!it->is_number()) {
    // nlohmann writes NaN and infinity as null, so null here means a broken export.
    throw RaceLineError("race line point " + std::to_string(index) + ": field \"" + key + "\" is " +
                            (it->is_null() ? "null (not finite)" : "not a number"),
                        std::nullopt, static_cast<int>(index));
  }
  return it->get<double>();
}

}  // namespace

RaceLine parseJsonRaceLine(std::string_view content) {
  nlohmann::json doc;
  try {
    doc = parseJsonWithinDepth(content);
  } catch (const JsonTooDeep& e) {
    throw RaceLineError(std::string("race line ") + e.what());
  } catch (const nlohmann::json::parse_error& e) {
    throw RaceLineError(std::string("race line JSON does not parse (byte ") +
                        std::to_string(e.byte) + "): " + e.what());
  }
  if (!doc.is_object() || !doc.contains("points") || !doc["points"].is_array()) {
    throw RaceLineError("race line JSON must be an object with a \"points\" array");
  }
  RaceLine result;
  const nlohmann::json& points = doc["points"];
  std::size_t index = 0;
  for (const nlohmann::json& p : points) {
    if (!p.is_object()) {
      throw RaceLineError("race line point " + std::to_string(index) + " is not an object",
                          std::nullopt, static_cast<int>(index));
    }
    result.s.push_back(numberField(p, "s_line", index));
    result.x.push_back(numberField(p, "x", index));
    result.y.push_back(numberField(p, "y", index));
    result.psi.push_back(numberField(p, "psi", index));
    result.kappa.push_back(numberField(p, "kappa", index));
    result.vx.push_back(numberField(p, "vx", index));
    result.ax.push_back(numberField(p, "ax", index, false));
    ++index;
  }
  if (!result.s.empty()) {
    const double s0 = result.s.front();
    result.length_m =
        result.s.back() - s0 +
        std::hypot(result.x.front() - result.x.back(), result.y.front() - result.y.back());
    for (double& s : result.s) s -= s0;
  }
  validateRaceLine(result);
  if (const auto corridor = doc.find("corridor"); corridor != doc.end()) {
    try {
      result.corridor = corridorFromJson(*corridor);
    } catch (const std::invalid_argument& e) {
      throw RaceLineError(std::string("race line JSON: ") + e.what());
    }
  }
  if (const auto model = doc.find("model"); model != doc.end()) {
    const std::optional<ModelKind> kind =
        model->is_string() ? parseModelKind(model->get<std::string>()) : std::nullopt;
    if (!kind) throw RaceLineError("race line JSON: \"model\" must be \"car\" or \"paper\"");
    result.model = kind;
  }
  const auto lap = doc.find("lap_time_s");
  result.lap_time_s = lap != doc.end() && lap->is_number() && lap->get<double>() > 0.0
                          ? lap->get<double>()
                          : profileLapTime(result);
  return result;
}

}  // namespace pitwall
