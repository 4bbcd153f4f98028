#include "api/comparison_json.hpp"

#include "api/sector_json.hpp"

namespace pitwall::api {

namespace {

const char* faster(double delta_s) {
  return delta_s > 0.0 ? "a" : delta_s < 0.0 ? "b" : "equal";
}

nlohmann::json sectorDeltaJson(const SectorDelta& d) {
  nlohmann::json j = sectorJson(d.sector);
  j["time_a_s"] = d.a.time_s;
  j["time_b_s"] = d.b.time_s;
  j["delta_s"] = d.delta_s;
  j["faster"] = faster(d.delta_s);
  j["a"] = sectorTimeJson(d.a);
  j["b"] = sectorTimeJson(d.b);
  return j;
}

}  // namespace

nlohmann::json comparisonJson(const RaceLineComparison& c, nlohmann::json a, nlohmann::json b) {
  a["lap_time_s"] = c.lap_time_a_s;
  b["lap_time_s"] = c.lap_time_b_s;
  nlohmann::json sectors = nlohmann::json::array();
  for (const SectorDelta& d : c.sectors) sectors.push_back(sectorDeltaJson(d));
  nlohmann::json largest = nlohmann::json::array();
  for (const SectorDelta& d : c.largest) largest.push_back(sectorDeltaJson(d));
  return {{"a", std::move(a)},
          {"b", std::move(b)},
          {"delta_s", c.delta_s},
          {"faster", faster(c.delta_s)},
          {"track_length_m", c.s.back()},
          {"samples",
           {{"s_m", c.s}, {"vx_a_mps", c.vx_a}, {"vx_b_mps", c.vx_b}, {"delta_t_s", c.delta_t}}},
          {"sectors", std::move(sectors)},
          {"largest_sectors", std::move(largest)}};
}

}  // namespace pitwall::api
