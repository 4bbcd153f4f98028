#pragma once

#include "api/api_types.hpp"
#include "api/service_context.hpp"

namespace pitwall::api {

// POST /v1/vehicles: a vehicle document (docs/vehicle.md) as the JSON body; omitted keys keep
// the default car's values and the stored parameters list every key.
ApiResponse createVehicle(ServiceContext& ctx, const ApiRequest& request);
ApiResponse listVehicles(ServiceContext& ctx, const ApiRequest& request);
ApiResponse getVehicle(ServiceContext& ctx, const ApiRequest& request);

}  // namespace pitwall::api
