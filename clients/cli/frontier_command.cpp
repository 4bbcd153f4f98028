// `pitwall frontier`: the lap-time-versus-energy frontier, a frontier job (a sweep of the energy
// budget) on a pitwall-server, followed to its end, its table printed.
#include <stdexcept>

#include "clients/cli/job_option_flags.hpp"
#include "clients/cli/remote_command_support.hpp"
#include "clients/cli/remote_commands.hpp"
#include "clients/cli/sweep_job.hpp"
#include "solver/lto/sweep_plan.hpp"

namespace pitwall::cli {

namespace {

// --energy FROM:TO:POINTS [kWh per lap]. The server judges the least budget and the number of
// points; what is wrong in the text itself is a usage error here.
nlohmann::json energyFromFlag(const CommandLine& cl) {
  const std::optional<std::string> spec = cl.option("energy");
  if (!spec) throw UsageError("frontier needs --energy FROM:TO:POINTS (0.04:0.07:11, kWh per lap)");
  SweepAxis axis;
  try {
    axis = parseSweepAxis("--energy=" + *spec);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (axis.values.size() < 2) {
    throw UsageError("--energy " + *spec + ": write FROM:TO:POINTS with at least 2 points");
  }
  if (!(axis.values.front() > 0.0) || !(axis.values.back() > axis.values.front())) {
    throw UsageError("--energy " + *spec +
                     ": the budgets must rise from a positive FROM to a larger TO (kWh per lap)");
  }
  return {
      {"from", axis.values.front()}, {"to", axis.values.back()}, {"points", axis.values.size()}};
}

}  // namespace

int runFrontierCommand(const std::vector<std::string>& args) {
  const CommandLine cl(args, sweepJobValueFlags({"energy"}), sweepJobSwitches());
  if (!cl.positional().empty())
    throw UsageError("unexpected argument '" + cl.positional()[0] + "'");
  nlohmann::json options = jobOptionsFromFlags(cl, "lto");
  options["energy"] = energyFromFlag(cl);
  return runSweepJob(cl, "frontier", options);
}

}  // namespace pitwall::cli
