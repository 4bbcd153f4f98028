#include "api/vehicle_handlers.hpp"

#include "api/client_quotas.hpp"
#include "api/json_body.hpp"
#include "api/pagination.hpp"
#include "api/problem.hpp"
#include "api/resource_json.hpp"
#include "solver/vehicle/vehicle_error.hpp"
#include "solver/vehicle/vehicle_json.hpp"
#include "storage/vehicle_store.hpp"

namespace pitwall::api {

ApiResponse createVehicle(ServiceContext& ctx, const ApiRequest& request) {
  const nlohmann::json doc = parseJsonObject(request.body);
  VehicleParams params;
  try {
    params = vehicleFromJson(doc);
  } catch (const VehicleError& e) {
    throw ApiError(422, "vehicle_rejected", "Vehicle rejected", e.what(),
                   nlohmann::json{{"field", e.key()}});
  }
  if (params.name.empty() || params.name.size() > 200) {
    throw invalidField("name", "must be 1 to 200 characters");
  }
  storage::VehicleRecord record;
  record.name = params.name;
  record.params = dumpJson(vehicleToJson(params));
  record.client = request.client;
  checkStoredBytesQuota(ctx.db(), ctx.limits().quotas, request.client,
                        record.name.size() + record.params.size());
  const storage::VehicleRecord stored = storage::VehicleStore(ctx.db()).insert(record);
  return createdResponse(vehicleJson(stored), "/v1/vehicles/" + std::to_string(stored.id));
}

ApiResponse listVehicles(ServiceContext& ctx, const ApiRequest& request) {
  const Page page = parsePage(request, ctx.limits().page_limit_max);
  const auto vehicles = storage::VehicleStore(ctx.db()).list(page.before_id, page.limit);
  return pageResponse(vehicles, page, vehicleJson);
}

ApiResponse getVehicle(ServiceContext& ctx, const ApiRequest& request) {
  const std::int64_t id = pathId(request);
  const auto vehicle = storage::VehicleStore(ctx.db()).find(id);
  if (!vehicle) throw notFound("vehicle", "no vehicle with id " + std::to_string(id));
  ApiResponse response;
  response.body = dumpJson(vehicleJson(*vehicle));
  return response;
}

}  // namespace pitwall::api
