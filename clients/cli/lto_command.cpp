#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "clients/cli/command_line.hpp"
#include "clients/cli/commands.hpp"
#include "clients/cli/input_error.hpp"
#include "clients/cli/job_progress.hpp"
#include "clients/cli/result_summary.hpp"
#include "solver/lto/lto_solver.hpp"
#include "solver/lto/race_line_export.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_source.hpp"
#include "solver/vehicle/corridor.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/vehicle_json.hpp"

namespace pitwall::cli {

int runLtoCommand(const std::vector<std::string>& args) {
  const CommandLine cl(args,
                       {"track", "vehicle", "nodes", "vmax", "out", "format", "max-iter", "scheme",
                        "linear-solver", "model", "energy-per-lap-kwh"},
                       {"progress", "no-refine", "sensitivities"});
  if (!cl.positional().empty())
    throw UsageError("unexpected argument '" + cl.positional()[0] + "'");
  const std::string track_path = cl.required("track");
  const std::string out_path = cl.required("out");
  RaceLineFormat format = RaceLineFormat::Tum;
  try {
    format = parseRaceLineFormat(cl.option("format").value_or("tum"));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  LtoOptions options;
  const auto model = parseModelKind(cl.option("model").value_or(toString(kDefaultModel)));
  if (!model) throw UsageError("--model must be car or paper");
  options.model = *model;
  try {
    options.scheme = parseLtoScheme(cl.option("scheme").value_or("hermite-simpson"));
    options.linear_solver =
        parseLtoLinearSolver(cl.option("linear-solver").value_or("block-chain"));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const std::optional<int> nodes = cl.integer("nodes");
  if (nodes && (*nodes < 10 || *nodes > 100000)) {
    throw UsageError("--nodes must be between 10 and 100000");
  }
  if (auto it = cl.integer("max-iter")) {
    if (*it < 1) throw UsageError("--max-iter must be at least 1");
    options.max_iterations = *it;
  }
  if (auto v = cl.number("vmax")) {
    if (*v <= 0.0) throw UsageError("--vmax must be positive (m/s)");
    options.vx_max = *v;
  }
  if (auto e = cl.number("energy-per-lap-kwh")) {
    if (!(*e > 0.0)) throw UsageError("--energy-per-lap-kwh must be positive (kWh)");
    options.energy_per_lap_kwh = *e;
  }
  const bool show_progress = cl.flag("progress");
  options.refine = !cl.flag("no-refine");

  return withInputErrors([&] {
    const VehicleParams vehicle =
        cl.option("vehicle") ? loadVehicleFile(*cl.option("vehicle")) : defaultVehicle();
    if (options.vx_max && *options.vx_max <= vehicle.vx_min) {
      throw UsageError("--vmax must exceed the vehicle's minimum speed");
    }
    const TrackSource source = loadTrackFile(track_path);
    const Track track = Track::fromSource(source);
    checkTrackFitsCar(track, corridorWidth(corridorOf(vehicle)));
    options.nodes = nodes ? *nodes : defaultLtoNodes(track, options.scheme);
    const double ds = track.length() / (options.nodes + 1);
    if (options.scheme == LtoScheme::Euler && ds > 2.0 * kMaxEulerNodeSpacing) {
      std::cerr << "pitwall: warning: Delta s = " << ds << " m; forward Euler may be unstable at "
                << "speed beyond ~2 m, and Ipopt may not converge (use --nodes "
                << defaultLtoNodes(track, options.scheme) << ")\n";
    }

    LtoProgressCallback progress;
    if (show_progress) {
      // The words the server's progress stream gives, from the same fields.
      progress = [](const LtoProgress& p) {
        const nlohmann::json data = {{"iteration", p.iteration},
                                     {"solve_iteration", p.solve_iteration},
                                     {"objective", p.objective},
                                     {"inf_pr", p.primal_infeasibility},
                                     {"grid", p.grid},
                                     {"max_grids", p.max_grids},
                                     {"grid_nodes", p.grid_nodes},
                                     {"stage", p.stage}};
        std::cerr << "pitwall: " << ltoProgressText(data) << "\n";
        return true;
      };
    }
    LtoResult result;
    try {
      result = solveLto(track, vehicle, options, progress);
    } catch (const std::invalid_argument& e) {
      // An option that does not fit this track and car (an energy budget no lap can keep).
      throw UsageError(e.what());
    }
    nlohmann::json summary = ltoSummaryJson(result);
    summary["track"] = track_path;
    summary["vehicle"] = vehicle.name;
    std::cerr << "pitwall: " << ltoResultLine(summary) << "\n";
    if (cl.flag("sensitivities")) std::cerr << sensitivityTable(summary);
    if (!result.solved()) {
      std::cout << summary.dump() << std::endl;
      return static_cast<int>(kExitNotSolved);
    }
    // Write to a temporary name first so a failed write never leaves a truncated race line.
    const std::string tmp = out_path + ".tmp";
    bool written = false;
    {
      std::ofstream out(tmp, std::ios::trunc);
      if (out) writeRaceLine(out, result, format);
      out.flush();
      written = static_cast<bool>(out);
    }
    if (!written || std::rename(tmp.c_str(), out_path.c_str()) != 0) {
      std::remove(tmp.c_str());
      std::cerr << "pitwall: cannot write " << out_path << "\n";
      summary["status"] = "io_error";
      std::cout << summary.dump() << std::endl;
      return static_cast<int>(kExitIoError);
    }
    summary["out"] = out_path;
    summary["format"] = toString(format);
    std::cout << summary.dump() << std::endl;
    return static_cast<int>(kExitOk);
  });
}

}  // namespace pitwall::cli
