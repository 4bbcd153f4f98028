#pragma once

#include <string>
#include <vector>

namespace pitwall::cli {

// Commands against a pitwall-server (--server URL, --token; or PITWALL_SERVER, PITWALL_TOKEN).
int runSubmitCommand(const std::vector<std::string>& args);
int runStatusCommand(const std::vector<std::string>& args);
int runWaitCommand(const std::vector<std::string>& args);
int runFetchCommand(const std::vector<std::string>& args);
int runJobsCommand(const std::vector<std::string>& args);
// A sim job's log (GET /v1/jobs/{id}/log): to --out FILE, or the CSV on stdout.
int runLogCommand(const std::vector<std::string>& args);
// A lap's analysis (GET /v1/jobs/{id}/analysis): laps and sectors as tables, or --json.
int runAnalysisCommand(const std::vector<std::string>& args);
// Two LTO jobs' race lines (GET /v1/compare): lap times, delta, the sectors that differ most.
int runCompareCommand(const std::vector<std::string>& args);
// A sweep job (one or two --param KEY=FROM:TO:POINTS), followed to its end: the table of lap
// times on stdout, --csv FILE for the CSV form.
int runSweepCommand(const std::vector<std::string>& args);
// A frontier job (--energy FROM:TO:POINTS, kWh per lap): the sweep of the energy budget, its
// table with the energy each lap used and the seconds per kWh.
int runFrontierCommand(const std::vector<std::string>& args);
// An identify job (docs/identify.md): the log uploaded (--log FILE) or named (--log-id N), the job
// queued; with --wait followed to its end, the identified values printed and, with --out-vehicle
// and --out, the identified car and its race line fetched.
int runIdentifyJobCommand(const std::vector<std::string>& args);

}  // namespace pitwall::cli
