#pragma once

#include <nlohmann/json.hpp>

#include "solver/lto/lto_options.hpp"
#include "solver/mpc/closed_loop.hpp"
#include "solver/track/track.hpp"

namespace pitwall::api {

// Job options as the API accepts them (docs/api.md). normalize* validate a request's "options"
// object (ApiError naming "options.<key>") and return it with every default filled in, which is
// what is stored and what the worker reads back, so a stored job says exactly how it was solved.
nlohmann::json normalizeLtoOptions(const nlohmann::json& options);
nlohmann::json normalizeSimOptions(const nlohmann::json& options);

// From normalized options. nodes = 0 means the default grid for the track and scheme.
LtoOptions ltoOptionsFromJson(const nlohmann::json& normalized, const Track& track);

// The plant vehicle (options.plant_vehicle_id) is a stored resource: the worker loads it.
using SimJobOptions = ClosedLoopOptions;
SimJobOptions simOptionsFromJson(const nlohmann::json& normalized);

}  // namespace pitwall::api
