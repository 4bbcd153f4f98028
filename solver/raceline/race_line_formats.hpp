#pragma once

// Internal to solver/raceline: one parser per file layout, dispatched by parseRaceLine.

#include <string_view>

#include "solver/raceline/race_line.hpp"

namespace pitwall {

RaceLine parseTumRaceLine(std::string_view content);
RaceLine parseJsonRaceLine(std::string_view content);

}  // namespace pitwall
