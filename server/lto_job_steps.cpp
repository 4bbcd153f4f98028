#include "server/lto_job_steps.hpp"

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "api/job_progress_estimate.hpp"
#include "api/result_handlers.hpp"
#include "solver/lto/lto_solver.hpp"
#include "solver/lto/race_line_export.hpp"
#include "storage/content_hash.hpp"
#include "storage/progress_writer.hpp"

namespace pitwall::server {

using nlohmann::json;

storage::JobFile makeJobFile(const std::string& name, const std::string& type,
                             std::string content) {
  storage::JobFile f;
  f.name = name;
  f.content_type = type;
  f.sha256 = storage::sha256Hex(content);
  f.content = std::move(content);
  return f;
}

LtoResult solveLtoWithProgress(storage::JobStore& jobs, const storage::JobRecord& job,
                               const Track& track, const VehicleParams& vehicle,
                               const LtoOptions& options, double progress_from) {
  storage::ProgressWriter writer(jobs, job.id, job.attempts);
  api::LtoProgressBar bar(options.tolerance);
  const auto finite = [](double v) { return std::isfinite(v) ? json(v) : json(); };
  const LtoProgressCallback progress = [&](const LtoProgress& p) {
    const double fraction = progress_from + (1.0 - progress_from) * bar.update(p);
    // "iteration" counts as the result does; the grid says which solve it belongs to.
    const json data = {{"iteration", p.iteration},
                       {"solve_iteration", p.solve_iteration},
                       {"objective", finite(p.objective)},
                       {"inf_pr", finite(p.primal_infeasibility)},
                       {"inf_du", finite(p.dual_infeasibility)},
                       {"mu", finite(p.barrier_parameter)},
                       {"grid", p.grid},
                       {"max_grids", p.max_grids},
                       {"grid_nodes", p.grid_nodes},
                       {"stage", p.stage},
                       {"progress", fraction}};
    if (!writer.write(fraction, "iteration", data.dump())) return false;
    return !writer.cancelRequested();
  };
  return solveLto(track, vehicle, options, progress);
}

void addRaceLineFiles(const LtoResult& result, storage::JobOutcome& outcome) {
  std::ostringstream tum, csv;
  writeTumRaceLine(tum, result);
  writeFullCsvRaceLine(csv, result);
  outcome.files.push_back(makeJobFile(api::kRaceLineTumFile, "text/csv", tum.str()));
  outcome.files.push_back(makeJobFile(api::kRaceLineCsvFile, "text/csv", csv.str()));
  outcome.files.push_back(
      makeJobFile(api::kRaceLineJsonFile, "application/json", raceLineToJson(result).dump()));
}

}  // namespace pitwall::server
