#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "solver/raceline/race_line_comparison.hpp"

namespace pitwall::api {

// The body of GET /v1/compare (docs/api.md); `a` and `b` describe the two sides.
nlohmann::json comparisonJson(const RaceLineComparison& comparison, nlohmann::json a,
                              nlohmann::json b);

}  // namespace pitwall::api
