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
// stops the solve at its next iteration (status Cancelled). `progress_from` is the share of the
// job done before the solve (an identify job's fit): the solve's progress fills the rest, so the
// job's progress never goes back.
LtoResult solveLtoWithProgress(storage::JobStore& jobs, const storage::JobRecord& job,
                               const Track& track, const VehicleParams& vehicle,
                               const LtoOptions& options, double progress_from = 0.0);

// The solved line's files (TUM, full CSV, JSON) under the names GET /v1/jobs/{id}/raceline serves.
void addRaceLineFiles(const LtoResult& result, storage::JobOutcome& outcome);

}  // namespace pitwall::server
