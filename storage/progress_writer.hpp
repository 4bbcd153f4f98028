#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "storage/job_store.hpp"

namespace pitwall::storage {

// What a worker's progress callback writes, and its cancel poll. Neither may fail the job on a
// transient lock or a database restart: a progress event is retried a bounded number of times and
// then skipped (the next one carries the newer state), a cancel poll that meets a lock reports "not
// yet".
class ProgressWriter {
 public:
  ProgressWriter(JobStore& jobs, std::int64_t job_id, int attempt, int tries = 3);

  // false when the attempt is no longer this worker's (requeued, cancelled, timed out): stop.
  bool write(double fraction, const std::string& kind, const std::string& data);
  // The cancel flag, read at most every 200 ms.
  bool cancelRequested();
  // Progress events dropped because the database stayed locked.
  int skipped() const { return skipped_; }

 private:
  JobStore& jobs_;
  std::int64_t job_id_;
  int attempt_;
  int tries_;
  int skipped_ = 0;
  std::chrono::steady_clock::time_point last_poll_{};
};

}  // namespace pitwall::storage
