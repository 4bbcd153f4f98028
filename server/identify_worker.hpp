#pragma once

#include <cstddef>

#include "solver/track/track.hpp"
#include "storage/database.hpp"
#include "storage/job_store.hpp"

namespace pitwall::server {

// An identify job's worker (docs/identify.md, "The identify job"): the job's log read against
// its track, the car's grip per axle and mass identified on it, the identified car's LTO line
// solved, and the identified car stored as a new vehicle with the outcome (in its transaction:
// a job that fails or is cancelled stores none). The identifier's refusals (too few usable rows,
// a parameter the log does not determine) fail the job with its message.
storage::JobOutcome runIdentify(storage::Database& db, storage::JobStore& jobs,
                                const storage::JobRecord& job, const Track& track,
                                const storage::VehicleRecord& nominal, std::size_t memory_mib);

}  // namespace pitwall::server
