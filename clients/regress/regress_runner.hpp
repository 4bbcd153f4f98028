#pragma once

#include <functional>
#include <string>
#include <vector>

#include "clients/regress/regress_suite.hpp"

namespace pitwall::cli {
class ServerClient;
}

namespace pitwall::regress {

using CaseLog = std::function<void(const std::string& line)>;

// Solves every case in this process, one after the other (Ipopt is not re-entrant anyway).
// The options are read by the same code as the server's, so both runs mean the same thing.
std::vector<CaseResult> runLocal(const Suite& suite, const CaseLog& log);

// Uploads each track and vehicle, submits every LTO job (then the sims) to the server and waits
// for them; the server runs them on its worker pool. `run_key` makes the submissions
// idempotent, so a rerun of a crashed nightly job does not solve everything twice.
std::vector<CaseResult> runOnServer(cli::ServerClient& client, const Suite& suite,
                                    const std::string& run_key, const CaseLog& log);

}  // namespace pitwall::regress
