#include "storage/deployment_store.hpp"

#include "storage/records.hpp"

namespace pitwall::storage {

namespace {

Deployment readDeployment(const Statement& st) {
  return {st.columnInt(0), st.columnInt(1),          st.columnInt(2),
          st.columnInt(3), st.columnOptionalText(4), st.columnText(5)};
}

constexpr const char* kSelect =
    "SELECT id, track_id, vehicle_id, job_id, note, pinned_at FROM deployments "
    "WHERE track_id = ? AND vehicle_id = ? ORDER BY id DESC LIMIT ?";

}  // namespace

Deployment DeploymentStore::pin(std::int64_t track_id, std::int64_t vehicle_id, std::int64_t job_id,
                                const std::optional<std::string>& note) {
  WriteTransaction tx(db_);
  Statement st = db_.prepare(
      std::string("INSERT INTO deployments (track_id, vehicle_id, job_id, note, pinned_at) "
                  "VALUES (?, ?, ?, ?, ") +
      db_.nowSql() + ")");
  st.bind(1, track_id).bind(2, vehicle_id).bind(3, job_id).bind(4, note);
  st.run();
  tx.commit();
  return *current(track_id, vehicle_id);
}

std::optional<Deployment> DeploymentStore::current(std::int64_t track_id, std::int64_t vehicle_id) {
  const auto rows = history(track_id, vehicle_id, 1);
  if (rows.empty()) return std::nullopt;
  return rows.front();
}

std::vector<Deployment> DeploymentStore::history(std::int64_t track_id, std::int64_t vehicle_id,
                                                 int limit) {
  Statement st = db_.prepare(kSelect);
  st.bind(1, track_id).bind(2, vehicle_id).bind(3, limit);
  std::vector<Deployment> out;
  while (st.step()) out.push_back(readDeployment(st));
  return out;
}

}  // namespace pitwall::storage
