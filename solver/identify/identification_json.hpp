#pragma once

#include <nlohmann/json.hpp>

#include "solver/identify/vehicle_identification.hpp"

namespace pitwall {

// The identification as the CLI, the sim's --adapt summary and the docs show it: each
// parameter's file value, identified value, standard error and 95% interval, and each residual
// channel's rms before and after (docs/identify.md).
nlohmann::json identificationJson(const VehicleIdentification& id);

}  // namespace pitwall
