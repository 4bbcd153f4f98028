#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace pitwall::server {

// Exit codes of a worker process, read by the supervisor.
enum WorkerExit : int {
  kWorkerDone = 0,     // the outcome (succeeded, failed or cancelled) is stored
  kWorkerCrashed = 1,  // an exception before the outcome was stored: retry
  kWorkerStale = 3,    // the attempt was no longer running (requeued, cancelled, timed out)
};

// Runs one attempt of one job in this process: loads its inputs from the database, solves,
// and stores the outcome and every progress event. Never runs an Ipopt solve concurrently
// with another in the same process (the supervisor gives each job its own process).
// `memory_mib` is the worker's budget (--worker-memory-mb): LTO refinement stops at the largest
// grid that fits it, and an allocation that fails anyway fails the job naming it.
int runWorker(const std::string& db_path, std::int64_t job_id, int attempt, std::size_t memory_mib);

}  // namespace pitwall::server
