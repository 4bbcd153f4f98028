#include "server/job_worker.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "api/job_options.hpp"
#include "api/job_progress_estimate.hpp"
#include "api/result_handlers.hpp"
#include "pitwall_version.hpp"
#include "server/identify_worker.hpp"
#include "server/lto_job_steps.hpp"
#include "server/sweep_worker.hpp"
#include "solver/lto/lto_solver.hpp"
#include "solver/lto/race_line_export.hpp"
#include "solver/mpc/qp_kernel.hpp"
#include "solver/raceline/race_line_file.hpp"
#include "solver/sim/sim_report.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_source.hpp"
#include "solver/vehicle/corridor.hpp"
#include "solver/vehicle/model_kind.hpp"
#include "solver/vehicle/vehicle_json.hpp"
#include "storage/busy_retry.hpp"
#include "storage/content_hash.hpp"
#include "storage/job_store.hpp"
#include "storage/open_database.hpp"
#include "storage/progress_writer.hpp"
#include "storage/track_store.hpp"
#include "storage/vehicle_store.hpp"

namespace pitwall::server {

namespace {

using nlohmann::json;
using storage::JobOutcome;

JobOutcome runLto(storage::JobStore& jobs, const storage::JobRecord& job, const Track& track,
                  const VehicleParams& vehicle, std::size_t memory_mib) {
  api::WorkerBounds bounds;
  bounds.memory_mib = memory_mib;
  const LtoOptions options = api::ltoOptionsFromJson(json::parse(job.options), track, bounds);
  // A cancelled solve stops at its next iteration and stores "cancelled" itself; the
  // supervisor's kill is the fallback for a hung worker.
  const LtoResult result = solveLtoWithProgress(jobs, job, track, vehicle, options);
  const auto finite = [](double v) { return std::isfinite(v) ? json(v) : json(); };
  JobOutcome outcome;
  json summary = ltoSummaryJson(result);
  summary["vehicle"] = vehicle.name;
  summary["solver_version"] = PITWALL_VERSION;
  if (result.solved()) {
    addRaceLineFiles(result, outcome);
    outcome.lap_times_s.push_back(result.lap_time_s);
    outcome.state = storage::JobState::Succeeded;
  } else {
    outcome.state = result.status == LtoStatus::Cancelled ? storage::JobState::Cancelled
                                                          : storage::JobState::Failed;
    outcome.error = std::string("LTO ") + toString(result.status) + ": " + result.message;
    // Ipopt turns a failed allocation into this status: the worker's RLIMIT_AS.
    if (result.ipopt_status == "Insufficient_Memory") {
      *outcome.error += " (the worker's memory is " + std::to_string(memory_mib) +
                        " MiB, the server's --worker-memory-mb)";
    }
  }
  outcome.result = summary.dump(-1, ' ', false, json::error_handler_t::replace);
  outcome.final_event_data = json{
      {"state", outcome.state},
      {"lap_time_s", result.solved() ? json(result.lap_time_s) : json()},
      {"objective", finite(result.objective)},
      {"iterations", result.iterations},
      {"nodes", result.nodes},
      {"refinements", result.refinements},
      {"solve_time_s", result.solve_time_s},
      {"error", outcome.error
                    ? json(*outcome.error)
                    : json()}}.dump();
  return outcome;
}

JobOutcome runSim(storage::Database& db, storage::JobStore& jobs, const storage::JobRecord& job,
                  const Track& track, const VehicleParams& vehicle) {
  const json options = json::parse(job.options);
  api::SimJobOptions o = api::simOptionsFromJson(options);
  const json plant_vehicle_id = options.value("plant_vehicle_id", json());
  if (!plant_vehicle_id.is_null()) {
    const auto record = storage::VehicleStore(db).find(plant_vehicle_id.get<std::int64_t>());
    if (!record) throw std::runtime_error("plant vehicle missing");
    o.plant_vehicle = vehicleFromJson(json::parse(record->params));
  }
  const auto line_file = jobs.file(*job.lto_job_id, api::kRaceLineJsonFile);
  if (!line_file)
    throw std::runtime_error("LTO job " + std::to_string(*job.lto_job_id) +
                             " has no stored race line");
  const RaceLine line = parseRaceLine(line_file->content, "raceline.json");
  storage::ProgressWriter writer(jobs, job.id, job.attempts);
  const SimProgressCallback progress = [&](const SimProgress& p) {
    const json data = {
        {"sim_time_s", p.sim_time_s},
        {"laps_completed", p.laps_completed},
        {"laps", o.sim.laps},
        {"s_m", p.s},
        {"last_lap_s", p.last_lap_s},
        {"lto_lap_time_s", line.lap_time_s},
        {"progress", api::simProgressFraction(p.laps_completed, p.s, track.length(), o.sim.laps)}};
    const double fraction = data.at("progress").get<double>();
    if (!writer.write(fraction, "progress", data.dump())) return false;
    return !writer.cancelRequested();
  };
  // Resolved once, so the result names the kernel the controller was given.
  o.mpc.qp_kernel = resolveQpKernel(o.mpc.qp_kernel);
  const SimResult result = runClosedLoop(track, vehicle, line, o, progress);
  json summary = simSummaryJson(result, o.sim.control_period_s);
  summary["lto_lap_time_s"] = line.lap_time_s;
  summary["plant_vehicle_id"] = plant_vehicle_id;
  summary["qp_kernel"] = qpKernelName(o.mpc.qp_kernel);
  // The controller's equations and the line's, and the warning `pitwall sim` gives when they
  // differ (a job that names another model than its LTO job's asked for it).
  summary["model"] = toString(o.mpc.model);
  summary["raceline_model"] = line.model ? json(toString(*line.model)) : json();
  const std::optional<std::string> model_warning = modelMismatch(line.model, o.mpc.model);
  summary["model_warning"] = model_warning ? json(*model_warning) : json();
  summary["solver_version"] = PITWALL_VERSION;
  JobOutcome outcome;
  std::ostringstream log;
  writeSimLogCsv(log, result);
  outcome.files.push_back(makeJobFile(api::kSimLogFile, "text/csv", log.str()));
  outcome.lap_times_s = result.lap_times_s;
  if (result.status == SimStatus::Completed) {
    outcome.state = storage::JobState::Succeeded;
  } else {
    outcome.state = result.status == SimStatus::Cancelled ? storage::JobState::Cancelled
                                                          : storage::JobState::Failed;
    outcome.error = std::string("simulation ") + toString(result.status) + ": " + result.message;
  }
  outcome.result = summary.dump(-1, ' ', false, json::error_handler_t::replace);
  outcome.final_event_data = json{{"state", outcome.state},
                                  {"lap_times_s", result.lap_times_s},
                                  {"error", outcome.error ? json(*outcome.error) : json()}}
                                 .dump();
  return outcome;
}

}  // namespace

int runWorker(const std::string& db_path, std::int64_t job_id, int attempt,
              std::size_t memory_mib) {
  try {
    const std::unique_ptr<storage::Database> connection = storage::openDatabase(db_path);
    storage::Database& db = *connection;
    storage::JobStore jobs(db);
    const auto job = jobs.find(job_id);
    if (!job || job->state != storage::JobState::Running || job->attempts != attempt)
      return kWorkerStale;
    const auto track_record = storage::TrackStore(db).findWithSource(job->track_id);
    const auto vehicle_record = storage::VehicleStore(db).find(job->vehicle_id);
    if (!track_record || !vehicle_record) throw std::runtime_error("track or vehicle missing");
    const Track track = Track::fromSource(parseTrack(track_record->source, track_record->filename));
    const VehicleParams vehicle = vehicleFromJson(json::parse(vehicle_record->params));
    checkTrackFitsCar(track, corridorWidth(corridorOf(vehicle)));
    const JobOutcome outcome =
        job->type == "lto"                ? runLto(jobs, *job, track, vehicle, memory_mib)
        : storage::isSweepType(job->type) ? runSweep(jobs, *job, track, vehicle, memory_mib)
        : job->type == "sweep_part"       ? runSweepPart(jobs, *job, track, vehicle, memory_mib)
        : job->type == "identify" ? runIdentify(db, jobs, *job, track, *vehicle_record, memory_mib)
                                  : runSim(db, jobs, *job, track, vehicle);
    // The outcome is the work of the whole attempt: a lock held past the busy timeout, or a
    // database restart (about 13 s of retries), must not throw it away.
    const bool stored = storage::retryOnBusy([&] { return jobs.finish(job_id, attempt, outcome); },
                                             10, std::chrono::milliseconds(200));
    return stored ? kWorkerDone : kWorkerStale;
  } catch (const std::exception& e) {
    // Bad stored input is not worth a retry, nor is a job larger than the worker's memory;
    // the supervisor decides from the exit code, so record it as the job's failure here when
    // we still can.
    const bool out_of_memory = dynamic_cast<const std::bad_alloc*>(&e) != nullptr;
    std::cerr << "pitwall-worker: job " << job_id << " attempt " << attempt << ": " << e.what()
              << "\n";
    try {
      const std::unique_ptr<storage::Database> db = storage::openDatabase(db_path);
      JobOutcome outcome;
      outcome.state = storage::JobState::Failed;
      outcome.error = out_of_memory ? "the worker ran out of its " + std::to_string(memory_mib) +
                                          " MiB of memory (the server's --worker-memory-mb)"
                                    : std::string("worker error: ") + e.what();
      outcome.final_event_data = json{{"state", "failed"}, {"error", *outcome.error}}.dump(
          -1, ' ', false, json::error_handler_t::replace);
      if (storage::JobStore(*db).finish(job_id, attempt, outcome)) return kWorkerDone;
    } catch (const std::exception&) {
    }
    return kWorkerCrashed;
  }
}

}  // namespace pitwall::server
