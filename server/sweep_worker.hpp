#pragma once

#include <cstddef>

#include "solver/track/track.hpp"
#include "solver/vehicle/vehicle_params.hpp"
#include "storage/job_store.hpp"

namespace pitwall::server {

// A sweep job's worker: it takes on the sweep's queued parts itself (claimPart) while any are
// left, so a sweep never waits for a free worker, then waits for the parts other workers (of any
// node) run, and finishes with the sweep's summary. Cancelling the sweep cancels its parts.
storage::JobOutcome runSweep(storage::JobStore& jobs, const storage::JobRecord& job,
                             const Track& track, const VehicleParams& vehicle,
                             std::size_t memory_mib);

// A sweep_part job: its chain of points, the first cold, each next one warm-started from the one
// before (continueLto), each point stored as it is solved. Points an earlier attempt stored are
// kept, not solved again. Stops when the part or its sweep is cancelled or the sweep ended.
// `lease_renewal`: for a part its sweep's worker runs in its own process, where no supervisor
// renews the part's lease.
storage::JobOutcome runSweepPart(storage::JobStore& jobs, const storage::JobRecord& part,
                                 const Track& track, const VehicleParams& vehicle,
                                 std::size_t memory_mib, bool lease_renewal = false);

}  // namespace pitwall::server
