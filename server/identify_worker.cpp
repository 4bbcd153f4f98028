#include "server/identify_worker.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "api/job_options.hpp"
#include "api/log_handlers.hpp"
#include "api/result_handlers.hpp"
#include "pitwall_version.hpp"
#include "server/lto_job_steps.hpp"
#include "solver/analysis/driven_log.hpp"
#include "solver/identify/identification_json.hpp"
#include "solver/identify/motion_samples.hpp"
#include "solver/identify/vehicle_identification.hpp"
#include "solver/lto/race_line_export.hpp"
#include "solver/vehicle/corridor.hpp"
#include "solver/vehicle/model_kind.hpp"
#include "solver/vehicle/vehicle_json.hpp"
#include "storage/log_store.hpp"
#include "storage/progress_writer.hpp"
#include "storage/utf8_prefix.hpp"

namespace pitwall::server {

namespace {

using nlohmann::json;
using storage::JobOutcome;

// The residuals CSV holds at most this many samples (every k-th of a longer log): a plot's worth.
constexpr std::size_t kMaxResidualRows = 5000;
// A stored vehicle's name, as an uploaded one is bounded.
constexpr std::size_t kMaxIdentifiedNameBytes = 200;
// The job's progress once the fit is done; the identified car's LTO takes it to 1.
constexpr double kIdentifiedProgress = 0.1;

std::string residualsCsv(const std::vector<SampleResidual>& residuals, std::size_t stride) {
  std::ostringstream out;
  out << "time_s,dvx_mps2_file,dvy_mps2_file,dr_radps2_file,dvx_mps2_identified,"
         "dvy_mps2_identified,dr_radps2_identified\n";
  char row[256];
  for (std::size_t i = 0; i < residuals.size(); i += stride) {
    const SampleResidual& r = residuals[i];
    std::snprintf(row, sizeof row, "%.4f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", r.time, r.nominal[0],
                  r.nominal[1], r.nominal[2], r.identified[0], r.identified[1], r.identified[2]);
    out << row;
  }
  return out.str();
}

JobOutcome failed(json summary, const std::string& error,
                  storage::JobState state = storage::JobState::Failed) {
  JobOutcome outcome;
  outcome.state = state;
  outcome.error = error;
  summary["status"] = state == storage::JobState::Cancelled ? "cancelled" : "failed";
  summary["error"] = error;
  outcome.result = summary.dump(-1, ' ', false, json::error_handler_t::replace);
  outcome.final_event_data =
      json{{"state", state}, {"error", error}}.dump(-1, ' ', false, json::error_handler_t::replace);
  return outcome;
}

}  // namespace

JobOutcome runIdentify(storage::Database& db, storage::JobStore& jobs,
                       const storage::JobRecord& job, const Track& track,
                       const storage::VehicleRecord& nominal_record, std::size_t memory_mib) {
  const json options = json::parse(job.options);
  const ModelKind model = *parseModelKind(options.at("model").get<std::string>());
  const VehicleParams nominal = vehicleFromJson(json::parse(nominal_record.params));
  if (!job.log_id) throw std::runtime_error("identify job without a log");
  const auto log_record = storage::LogStore(db).findWithSource(*job.log_id);
  if (!log_record) throw std::runtime_error("log " + std::to_string(*job.log_id) + " missing");
  json summary = {{"model", toString(model)},
                  {"log_id", *job.log_id},
                  {"nominal_vehicle_id", nominal_record.id},
                  {"nominal_vehicle", nominal.name},
                  {"solver_version", PITWALL_VERSION}};

  DrivenLog log;
  try {
    log = parseDrivenLog(log_record->source, track.length(), api::kMaxLogRows);
  } catch (const DrivenLogError& e) {
    return failed(summary, std::string("log ") + std::to_string(*job.log_id) + ": " + e.what());
  }
  const std::vector<MotionSample> samples = motionSamples(log.rows);
  IdentificationOptions identification_options;
  identification_options.model = model;
  VehicleIdentification id;
  try {
    id = identifyVehicle(nominal, samples, identification_options);
  } catch (const IdentificationError& e) {
    summary["log_rows"] = log.rows.size();
    summary["usable_rows"] = samples.size();
    return failed(summary, std::string("identification refused: ") + e.what());
  }
  summary["log_rows"] = log.rows.size();
  summary["identification"] = identificationJson(id);
  storage::ProgressWriter writer(jobs, job.id, job.attempts);
  writer.write(kIdentifiedProgress, "identified",
               json{{"identification", summary["identification"]}}.dump());
  if (writer.cancelRequested())
    return failed(summary, "cancelled by request", storage::JobState::Cancelled);

  VehicleParams identified = id.vehicle;
  identified.name = storage::utf8Prefix(
      nominal.name + " (identified from log " + log_record->name + ")", kMaxIdentifiedNameBytes);
  summary["vehicle"] = identified.name;
  try {
    checkTrackFitsCar(track, corridorWidth(corridorOf(identified)));
  } catch (const std::exception& e) {
    return failed(summary, std::string("the identified car: ") + e.what());
  }
  api::WorkerBounds bounds;
  bounds.memory_mib = memory_mib;
  // The LTO options were normalized when the job was queued, with the server's job time limit
  // (max_cpu_time_s); a job queued without them takes this worker's defaults.
  const json lto_json = options.contains("lto")
                            ? options.at("lto")
                            : api::normalizeLtoOptions({{"model", toString(model)}}, bounds);
  const LtoOptions lto_options = api::ltoOptionsFromJson(lto_json, track, bounds);
  const LtoResult line =
      solveLtoWithProgress(jobs, job, track, identified, lto_options, kIdentifiedProgress);
  summary["lto_options"] = lto_json;
  summary["lto"] = ltoSummaryJson(line);
  if (!line.solved()) {
    const bool cancelled = line.status == LtoStatus::Cancelled;
    return failed(
        summary,
        std::string("LTO of the identified car ") + toString(line.status) + ": " + line.message,
        cancelled ? storage::JobState::Cancelled : storage::JobState::Failed);
  }

  JobOutcome outcome;
  addRaceLineFiles(line, outcome);
  const std::vector<SampleResidual> residuals = sampleResiduals(nominal, id, samples, model);
  const std::size_t stride =
      std::max<std::size_t>(1, (residuals.size() + kMaxResidualRows - 1) / kMaxResidualRows);
  outcome.files.push_back(
      makeJobFile(api::kIdentifyResidualsFile, "text/csv", residualsCsv(residuals, stride)));
  summary["residual_samples"] = {{"samples", residuals.size()}, {"stride", stride}};
  summary["status"] = "identified";
  // No lap_times row: those are keyed by the job's vehicle, the nominal car, and this lap is
  // the identified car's (it is in the result and the stored line).
  summary["lap_time_s"] = line.lap_time_s;
  outcome.state = storage::JobState::Succeeded;
  outcome.result = summary.dump(-1, ' ', false, json::error_handler_t::replace);
  outcome.final_event_data =
      json{{"state", "succeeded"}, {"lap_time_s", line.lap_time_s}, {"error", nullptr}}.dump();
  storage::VehicleRecord vehicle;
  vehicle.name = identified.name;
  vehicle.params = vehicleToJson(identified).dump(-1, ' ', false, json::error_handler_t::replace);
  vehicle.client = job.client;
  vehicle.parent_vehicle_id = nominal_record.id;
  vehicle.log_id = *job.log_id;
  outcome.new_vehicle = vehicle;
  return outcome;
}

}  // namespace pitwall::server
