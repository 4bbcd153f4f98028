#pragma once

#include <nlohmann/json.hpp>

#include "solver/analysis/lap_sectors.hpp"

namespace pitwall::api {

// A sector as every answer names it: number (1, 2, ... from the start line), name ("T3",
// "T3-T4", "S2"), kind, corner (its number, corners only), s_start_m, s_end_m.
nlohmann::json sectorJson(const Sector& sector);
// One lap through a sector: time_s, v_entry_mps, v_min_mps, s_min_m, v_exit_mps.
nlohmann::json sectorTimeJson(const SectorTime& time);

}  // namespace pitwall::api
