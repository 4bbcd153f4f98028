#pragma once

#include <nlohmann/json.hpp>

#include "api/api_types.hpp"
#include "storage/records.hpp"

namespace pitwall::api {

nlohmann::json trackJson(const storage::TrackRecord& track);
nlohmann::json vehicleJson(const storage::VehicleRecord& vehicle);
nlohmann::json jobJson(const storage::JobRecord& job);
nlohmann::json logJson(const storage::LogRecord& log);

// 201 with the stored resource as the body and its URL in Location.
ApiResponse createdResponse(const nlohmann::json& body, const std::string& location);

// Dumps for a response body; invalid UTF-8 from user input is replaced, never thrown on.
std::string dumpJson(const nlohmann::json& value);

}  // namespace pitwall::api
