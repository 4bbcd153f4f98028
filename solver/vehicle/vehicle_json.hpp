#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// The vehicle document format is described key by key in docs/vehicle.md. In short: SI units in
// the key names, every key optional (an omitted key keeps the default car's value), unknown keys
// rejected. All readers return validated parameters and throw VehicleError otherwise.

VehicleParams vehicleFromJson(const nlohmann::json& document);

// Parse errors name the line and column of the offending character.
VehicleParams parseVehicleJson(std::string_view text);

// Errors are prefixed with the path of the file.
VehicleParams loadVehicleFile(const std::string& path);

// Every key, so the output documents the whole parameter set (`pitwall vehicle default`).
// Does not validate: NaN or Inf members would be written as null and then refused on reading.
nlohmann::json vehicleToJson(const VehicleParams& params);

}  // namespace pitwall
