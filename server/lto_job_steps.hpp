#pragma once

#include <string>

#include "solver/lto/lto_options.hpp"
#include "solver/lto/lto_result.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/vehicle_params.hpp"
#include "storage/job_store.hpp"

namespace pitwall::server {

// The steps every job that solves a race line takes (lto, identify).

storage::JobFile makeJobFile(const std::string& name, const std::string& type, std::string content);

// Solves with one "iteration" event per Ipopt iteration on the job's stream; a cancel request
// stops the solve at its next iteration (status Cancelled).
LtoResult solveLtoWithProgress(storage::JobStore& jobs, const storage::JobRecord& job,
                               const Track& track, const VehicleParams& vehicle,
                               const LtoOptions& options);

// The solved line's files (TUM, full CSV, JSON) under the names GET /v1/jobs/{id}/raceline serves.
void addRaceLineFiles(const LtoResult& result, storage::JobOutcome& outcome);

}  // namespace pitwall::server
