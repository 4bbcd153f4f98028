// pitwall: the command-line front end of the solver core.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "clients/cli/command_line.hpp"
#include "clients/cli/commands.hpp"
#include "clients/cli/remote_commands.hpp"

namespace {

constexpr const char* kUsage = R"(usage:
  pitwall track info TRACK
  pitwall vehicle default
  pitwall vehicle check FILE
  pitwall lto --track TRACK [--vehicle FILE] [--nodes N] [--vmax MPS] --out FILE
              [--format tum|csv|json] [--max-iter K] [--progress]
  pitwall sim --track TRACK --raceline FILE [--vehicle FILE] [--plant full|model]
              [--plant-vehicle FILE] [--reference raceline|centerline] [--horizon N]
              [--no-terminal] [--delay-steps D] [--grip-scale G] [--qp-cap N] [--track-margin M]
              [--laps K] [--start flying|rest] [--max-time S] [--out LOG.csv]

against a pitwall-server (--server URL or $PITWALL_SERVER, default http://127.0.0.1:8080;
--token T or $PITWALL_TOKEN):
  pitwall submit (--track FILE [--name N] | --track-id N) [--vehicle FILE | --vehicle-id N]
                 [--nodes N] [--vmax MPS] [--max-iter K] [--idempotency-key K] [--wait] [--timeout S]
  pitwall submit --lto-job N [--vehicle-id N] [--horizon N] [--no-terminal] [--laps K]
                 [--reference raceline|centerline] [--start flying|rest] [--wait]
  pitwall status JOB
  pitwall wait JOB [--timeout S] [--quiet]     progress bar on a terminal, plain lines otherwise
  pitwall fetch (JOB | --track-id N [--vehicle-id N]) [--format tum|csv|json] --out FILE
  pitwall jobs [--state S] [--type lto|sim] [--track-id N] [--vehicle-id N] [--limit N]
  pitwall regress --suite SUITE.json (--local | --server URL) (--baseline FILE | --against-db)
                  [--junit FILE] [--html FILE] [--data-dir DIR] [--write-baseline FILE]
                  [--no-record]      exit 1 when a case regressed (docs/regress.md)

TRACK: TUM/EPFL centre-line CSV, fssim cone YAML, FSDS/EUFS/EPFL cone CSV, MPCC or Pitwall JSON.
The last stdout line of every command is one JSON object.
exit codes: 0 ok, 1 not solved (lto) / not completed (sim) / job failed or cancelled, 2 usage,
            3 bad track or vehicle input (or the server refused the request), 4 output not written,
            5 server unreachable or server error, 6 wait timed out
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace pitwall::cli;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "-h" || args[0] == "--help" || args[0] == "help") {
    std::cout << kUsage;
    return args.empty() ? kExitUsage : kExitOk;
  }
  const std::string command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    if (command == "track") return runTrackCommand(rest);
    if (command == "vehicle") return runVehicleCommand(rest);
    if (command == "lto") return runLtoCommand(rest);
    if (command == "sim") return runSimCommand(rest);
    if (command == "regress") return runRegressCommand(rest);
    if (command == "submit") return runSubmitCommand(rest);
    if (command == "status") return runStatusCommand(rest);
    if (command == "wait") return runWaitCommand(rest);
    if (command == "fetch") return runFetchCommand(rest);
    if (command == "jobs") return runJobsCommand(rest);
    throw UsageError("unknown command '" + command + "'");
  } catch (const UsageError& e) {
    std::cerr << "pitwall: " << e.what() << "\n\n" << kUsage;
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "pitwall: internal error: " << e.what() << "\n";
    return kExitNotSolved;
  }
}
