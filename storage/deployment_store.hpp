#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "storage/database.hpp"

namespace pitwall::storage {

struct Deployment {
  std::int64_t id = 0;
  std::int64_t track_id = 0;
  std::int64_t vehicle_id = 0;
  std::int64_t job_id = 0;
  std::optional<std::string> note;
  std::string pinned_at;
};

// Which race line a car drives on a track: pins are appended, the newest per track and vehicle
// is the deployed one, and the history says what was deployed before.
class DeploymentStore {
 public:
  explicit DeploymentStore(Database& db) : db_(db) {}

  Deployment pin(std::int64_t track_id, std::int64_t vehicle_id, std::int64_t job_id,
                 const std::optional<std::string>& note);
  std::optional<Deployment> current(std::int64_t track_id, std::int64_t vehicle_id);
  std::vector<Deployment> history(std::int64_t track_id, std::int64_t vehicle_id, int limit);

 private:
  Database& db_;
};

}  // namespace pitwall::storage
