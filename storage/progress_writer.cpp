#include "storage/progress_writer.hpp"

#include <iostream>

#include "storage/busy_retry.hpp"

namespace pitwall::storage {

ProgressWriter::ProgressWriter(JobStore& jobs, std::int64_t job_id, int attempt, int tries)
    : jobs_(jobs), job_id_(job_id), attempt_(attempt), tries_(tries) {}

bool ProgressWriter::write(double fraction, const std::string& kind, const std::string& data) {
  try {
    return retryOnBusy(
        [&] { return jobs_.recordProgress(job_id_, attempt_, fraction, kind, data); }, tries_,
        std::chrono::milliseconds(100));
  } catch (const StorageError& e) {
    if (!isTransient(e)) throw;
    ++skipped_;
    std::cerr << "pitwall-worker: job " << job_id_
              << ": progress event skipped, database busy or unreachable (" << e.what() << ")\n";
    return true;
  }
}

bool ProgressWriter::cancelRequested() {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_poll_ < std::chrono::milliseconds(200)) return false;
  last_poll_ = now;
  try {
    const auto job = jobs_.find(job_id_);
    return !job || job->cancel_requested;
  } catch (const StorageError& e) {
    if (!isTransient(e)) throw;
    return false;  // asked again at the next poll
  }
}

}  // namespace pitwall::storage
