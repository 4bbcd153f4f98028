#include "storage/vehicle_store.hpp"

#include <string>

namespace pitwall::storage {

namespace {

VehicleRecord readVehicle(const Statement& st) {
  VehicleRecord v;
  v.id = st.columnInt(0);
  v.name = st.columnText(1);
  v.params = st.columnText(2);
  v.is_default = st.columnInt(3) != 0;
  v.created_at = st.columnText(4);
  v.client = st.columnText(5);
  v.stored_bytes = st.columnInt(6);
  v.parent_vehicle_id = st.columnOptionalInt(7);
  v.log_id = st.columnOptionalInt(8);
  v.job_id = st.columnOptionalInt(9);
  return v;
}

constexpr const char* kColumns =
    "id, name, params, is_default, created_at, client, stored_bytes, parent_vehicle_id, log_id, "
    "job_id";

}  // namespace

VehicleRecord VehicleStore::insert(const VehicleRecord& vehicle) {
  WriteTransaction tx(db_);
  const std::int64_t id = insertInTransaction(vehicle);
  tx.commit();
  return *find(id);
}

std::int64_t VehicleStore::insertInTransaction(const VehicleRecord& vehicle) {
  Statement st = db_.prepare(
      std::string("INSERT INTO vehicles (name, params, is_default, client, stored_bytes, "
                  "parent_vehicle_id, log_id, job_id, created_at) VALUES (?, ?, 0, ?, ?, ?, ?, "
                  "?, ") +
      db_.nowSql() + ") RETURNING id");
  st.bind(1, vehicle.name).bind(2, vehicle.params).bind(3, vehicle.client);
  st.bind(4, static_cast<std::int64_t>(vehicle.name.size() + vehicle.params.size()));
  st.bind(5, vehicle.parent_vehicle_id).bind(6, vehicle.log_id).bind(7, vehicle.job_id);
  st.step();
  const std::int64_t id = st.columnInt(0);
  st.run();
  return id;
}

std::int64_t VehicleStore::ensureDefault(const std::string& name, const std::string& params_json) {
  WriteTransaction tx(db_);
  Statement existing = db_.prepare("SELECT id FROM vehicles WHERE is_default = 1 LIMIT 1");
  if (existing.step()) return existing.columnInt(0);
  Statement st = db_.prepare(
      std::string("INSERT INTO vehicles (name, params, is_default, created_at) VALUES (?, ?, 1, ") +
      db_.nowSql() + ") RETURNING id");
  st.bind(1, name).bind(2, params_json);
  st.step();
  const std::int64_t id = st.columnInt(0);
  st.run();
  tx.commit();
  return id;
}

std::optional<VehicleRecord> VehicleStore::find(std::int64_t id) {
  Statement st = db_.prepare(std::string("SELECT ") + kColumns + " FROM vehicles WHERE id = ?");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return readVehicle(st);
}

std::vector<VehicleRecord> VehicleStore::list(std::optional<std::int64_t> before_id, int limit) {
  Statement st = db_.prepare(std::string("SELECT ") + kColumns +
                             " FROM vehicles WHERE (?1 IS NULL OR id < ?1) ORDER BY id DESC "
                             "LIMIT ?2");
  st.bind(1, before_id).bind(2, limit);
  std::vector<VehicleRecord> out;
  while (st.step()) out.push_back(readVehicle(st));
  return out;
}

}  // namespace pitwall::storage
