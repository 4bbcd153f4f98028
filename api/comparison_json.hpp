#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "solver/raceline/race_line_comparison.hpp"

namespace pitwall::api {

// The lap of a stored race-line JSON (solver/lto/race_line_export.cpp): each point's centre-line
// s, time and vx, and the file's lap_time_s. Throws std::invalid_argument naming the point.
LapProfile lapProfileFromRaceLineJson(const std::string& content);

// The body of GET /v1/compare (docs/api.md); `a` and `b` describe the two jobs.
nlohmann::json comparisonJson(const RaceLineComparison& comparison, nlohmann::json a,
                              nlohmann::json b);

}  // namespace pitwall::api
