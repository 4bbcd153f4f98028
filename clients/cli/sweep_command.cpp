// `pitwall sweep`: a sweep job on a pitwall-server, followed to its end, its table printed.
#include <stdexcept>

#include "clients/cli/job_option_flags.hpp"
#include "clients/cli/remote_command_support.hpp"
#include "clients/cli/remote_commands.hpp"
#include "clients/cli/sweep_job.hpp"
#include "solver/lto/sweep_plan.hpp"

namespace pitwall::cli {

namespace {

nlohmann::json paramsFromFlags(const CommandLine& cl) {
  const std::vector<std::string> specs = cl.options("param");
  if (specs.empty() || specs.size() > 2) {
    throw UsageError("sweep needs one or two --param KEY=FROM:TO:POINTS (mass_kg=150:250:11)");
  }
  nlohmann::json params = nlohmann::json::array();
  for (const std::string& spec : specs) {
    try {
      const SweepAxis axis = parseSweepAxis(spec);
      params.push_back({{"name", axis.key},
                        {"from", axis.values.front()},
                        {"to", axis.values.back()},
                        {"points", axis.values.size()}});
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--param ") + e.what());
    }
  }
  return params;
}

}  // namespace

int runSweepCommand(const std::vector<std::string>& args) {
  const CommandLine cl(args, sweepJobValueFlags({"param"}), sweepJobSwitches());
  if (!cl.positional().empty())
    throw UsageError("unexpected argument '" + cl.positional()[0] + "'");
  nlohmann::json options = jobOptionsFromFlags(cl, "lto");
  options["params"] = paramsFromFlags(cl);
  return runSweepJob(cl, "sweep", options);
}

}  // namespace pitwall::cli
