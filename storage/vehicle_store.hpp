#pragma once

#include <optional>
#include <vector>

#include "storage/database.hpp"
#include "storage/records.hpp"

namespace pitwall::storage {

class VehicleStore {
 public:
  explicit VehicleStore(Database& db) : db_(db) {}

  // Stores name, params, client and the identification links (parent, log, job).
  VehicleRecord insert(const VehicleRecord& vehicle);
  // The same in the caller's write transaction; returns the new id.
  std::int64_t insertInTransaction(const VehicleRecord& vehicle);
  // Inserts the default car once (is_default = 1) if no default exists; returns its id.
  std::int64_t ensureDefault(const std::string& name, const std::string& params_json);
  std::optional<VehicleRecord> find(std::int64_t id);
  std::vector<VehicleRecord> list(std::optional<std::int64_t> before_id, int limit);

 private:
  Database& db_;
};

}  // namespace pitwall::storage
