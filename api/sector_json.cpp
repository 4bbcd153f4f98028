#include "api/sector_json.hpp"

namespace pitwall::api {

nlohmann::json sectorJson(const Sector& sector) {
  nlohmann::json j = {{"number", sector.number},
                      {"name", sector.name},
                      {"kind", toString(sector.kind)},
                      {"s_start_m", sector.s_start_m},
                      {"s_end_m", sector.s_end_m}};
  if (sector.kind == SectorKind::Corner) j["corner"] = sector.corner;
  return j;
}

nlohmann::json sectorTimeJson(const SectorTime& time) {
  return {{"time_s", time.time_s},
          {"v_entry_mps", time.v_entry_mps},
          {"v_min_mps", time.v_min_mps},
          {"s_min_m", time.s_min_m},
          {"v_exit_mps", time.v_exit_mps}};
}

}  // namespace pitwall::api
