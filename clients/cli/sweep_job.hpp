#pragma once

// What `pitwall sweep` and `pitwall frontier` share: the flags of a job that fans out into
// points, its submission (track and vehicle by file or id), following it to its end, and its
// table printed for a person (and written as CSV with --csv).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "clients/cli/command_line.hpp"

namespace pitwall::cli {

// The value flags and switches of such a command: the common ones, the LTO option flags and
// `own` (the command's parameter flags: "param", "energy").
std::vector<std::string> sweepJobValueFlags(const std::vector<std::string>& own);
std::vector<std::string> sweepJobSwitches();

// Submits a job of `type` ("sweep", "frontier") with `options`, follows it, prints its table
// and the summary line. Returns the exit code.
int runSweepJob(const CommandLine& cl, const std::string& type, const nlohmann::json& options);

}  // namespace pitwall::cli
