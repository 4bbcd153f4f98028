#include "api/service_context.hpp"

#include <map>
#include <memory>

#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/vehicle_json.hpp"
#include "storage/migrations.hpp"
#include "storage/open_database.hpp"
#include "storage/vehicle_store.hpp"

namespace pitwall::api {

ServiceContext::ServiceContext(std::string db_path, ServiceLimits limits)
    : db_path_(std::move(db_path)),
      limits_(limits),
      stream_slots_(limits.max_open_streams, limits.quotas.max_streams) {
  storage::Database& connection = db();
  storage::migrate(connection);
  const VehicleParams car = defaultVehicle();
  default_vehicle_id_ =
      storage::VehicleStore(connection).ensureDefault(car.name, vehicleToJson(car).dump());
}

storage::Database& ServiceContext::db() {
  // Keyed by path so that two contexts (tests) in one thread never share a connection.
  thread_local std::map<std::string, std::unique_ptr<storage::Database>> connections;
  std::unique_ptr<storage::Database>& slot = connections[db_path_];
  if (!slot) slot = storage::openDatabase(db_path_);
  return *slot;
}

}  // namespace pitwall::api
