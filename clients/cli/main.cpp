// pitwall: the command-line front end of the solver core.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "clients/cli/command_line.hpp"
#include "clients/cli/command_usage.hpp"
#include "clients/cli/commands.hpp"
#include "clients/cli/remote_commands.hpp"
#include "pitwall_version.hpp"

int main(int argc, char** argv) {
  using namespace pitwall::cli;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "-h" || args[0] == "--help" || args[0] == "help") {
    std::cout << fullUsage();
    return args.empty() ? kExitUsage : kExitOk;
  }
  if (args[0] == "--version") {
    // The same string the server writes into race-line results and X-Pitwall-Solver-Version.
    std::cout << PITWALL_VERSION << "\n";
    return kExitOk;
  }
  const std::string command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  const std::string usage = commandUsage(command);
  if (!usage.empty() && asksForHelp(rest)) {
    std::cout << usage;
    return kExitOk;
  }
  try {
    if (command == "track") return runTrackCommand(rest);
    if (command == "vehicle") return runVehicleCommand(rest);
    if (command == "lto") return runLtoCommand(rest);
    if (command == "sim") return runSimCommand(rest);
    if (command == "regress") return runRegressCommand(rest);
    if (command == "identify") return runIdentifyCommand(rest);
    if (command == "submit") return runSubmitCommand(rest);
    if (command == "status") return runStatusCommand(rest);
    if (command == "wait") return runWaitCommand(rest);
    if (command == "fetch") return runFetchCommand(rest);
    if (command == "jobs") return runJobsCommand(rest);
    if (command == "compare") return runCompareCommand(rest);
    if (command == "sweep") return runSweepCommand(rest);
    if (command == "frontier") return runFrontierCommand(rest);
    if (command == "identify-job") return runIdentifyJobCommand(rest);
    if (command == "log") return runLogCommand(rest);
    if (command == "analysis") return runAnalysisCommand(rest);
    throw UsageError("unknown command '" + command + "' (pitwall --help lists them)");
  } catch (const UsageError& e) {
    std::cerr << "pitwall: " << e.what() << "\n\n" << (usage.empty() ? fullUsage() : usage);
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "pitwall: internal error: " << e.what() << "\n";
    return kExitNotSolved;
  }
}
