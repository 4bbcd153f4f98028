#include "api/comparison_json.hpp"

#include <stdexcept>

namespace pitwall::api {

namespace {

nlohmann::json sectorJson(const SectorDelta& d) {
  return {{"index", d.index},
          {"s_start_m", d.s_start_m},
          {"s_end_m", d.s_end_m},
          {"time_a_s", d.time_a_s},
          {"time_b_s", d.time_b_s},
          {"delta_s", d.delta_s},
          {"faster", d.delta_s > 0.0   ? "a"
                     : d.delta_s < 0.0 ? "b"
                                       : "equal"}};
}

double pointNumber(const nlohmann::json& point, const char* key, std::size_t index) {
  const auto it = point.find(key);
  if (it == point.end() || !it->is_number()) {
    throw std::invalid_argument("race line point " + std::to_string(index) + " has no number \"" +
                                key + "\"");
  }
  return it->get<double>();
}

}  // namespace

LapProfile lapProfileFromRaceLineJson(const std::string& content) {
  const nlohmann::json doc = nlohmann::json::parse(content, nullptr, false);
  if (!doc.is_object() || !doc.contains("points") || !doc.at("points").is_array()) {
    throw std::invalid_argument("the stored race line has no \"points\" array");
  }
  LapProfile lap;
  std::size_t index = 0;
  for (const nlohmann::json& p : doc.at("points")) {
    lap.s.push_back(pointNumber(p, "s", index));
    lap.time.push_back(pointNumber(p, "time", index));
    lap.vx.push_back(pointNumber(p, "vx", index));
    ++index;
  }
  const auto lap_time = doc.find("lap_time_s");
  if (lap_time == doc.end() || !lap_time->is_number()) {
    throw std::invalid_argument("the stored race line has no lap_time_s");
  }
  lap.lap_time_s = lap_time->get<double>();
  return lap;
}

nlohmann::json comparisonJson(const RaceLineComparison& c, nlohmann::json a, nlohmann::json b) {
  a["lap_time_s"] = c.lap_time_a_s;
  b["lap_time_s"] = c.lap_time_b_s;
  nlohmann::json sectors = nlohmann::json::array();
  for (const SectorDelta& d : c.sectors) sectors.push_back(sectorJson(d));
  nlohmann::json largest = nlohmann::json::array();
  for (const SectorDelta& d : c.largest) largest.push_back(sectorJson(d));
  return {{"a", std::move(a)},
          {"b", std::move(b)},
          {"delta_s", c.delta_s},
          {"faster", c.delta_s > 0.0   ? "a"
                     : c.delta_s < 0.0 ? "b"
                                       : "equal"},
          {"track_length_m", c.s.back()},
          {"samples",
           {{"s_m", c.s}, {"vx_a_mps", c.vx_a}, {"vx_b_mps", c.vx_b}, {"delta_t_s", c.delta_t}}},
          {"sectors", std::move(sectors)},
          {"largest_sectors", std::move(largest)}};
}

}  // namespace pitwall::api
