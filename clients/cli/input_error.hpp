#pragma once

#include <functional>

namespace pitwall::cli {

// Runs body; a TrackError, VehicleError, DrivenLogError or IdentificationError becomes a
// message on stderr, a JSON line {"status":"bad_input", ...} on stdout and kExitBadInput, so
// scripts see the same contract as for a solve.
int withInputErrors(const std::function<int()>& body);

}  // namespace pitwall::cli
