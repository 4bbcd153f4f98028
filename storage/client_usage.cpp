#include "storage/client_usage.hpp"

namespace pitwall::storage {

std::int64_t ClientUsage::storedBytes(const std::string& client) {
  Statement st = db_.prepare(
      "SELECT CAST((SELECT COALESCE(SUM(stored_bytes), 0) FROM tracks WHERE client = ?1) + "
      "(SELECT COALESCE(SUM(stored_bytes), 0) FROM vehicles WHERE client = ?1) + "
      "(SELECT COALESCE(SUM(stored_bytes), 0) FROM logs WHERE client = ?1) + "
      "(SELECT COALESCE(SUM(stored_bytes), 0) FROM regress_runs WHERE client = ?1) AS BIGINT)");
  st.bind(1, client);
  st.step();
  return st.columnInt(0);
}

int ClientUsage::queuedJobs(const std::string& client) {
  Statement st = db_.prepare("SELECT count(*) FROM jobs WHERE client = ? AND state = 'queued'");
  st.bind(1, client);
  st.step();
  return static_cast<int>(st.columnInt(0));
}

}  // namespace pitwall::storage
