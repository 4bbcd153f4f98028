#include "server/sweep_worker.hpp"

#include <chrono>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "api/job_options.hpp"
#include "api/sweep_options.hpp"
#include "api/sweep_table.hpp"
#include "pitwall_version.hpp"
#include "solver/lto/lto_solver.hpp"
#include "solver/lto/race_line_export.hpp"
#include "storage/busy_retry.hpp"
#include "storage/progress_writer.hpp"
#include "storage/sweep_point_store.hpp"

namespace pitwall::server {

namespace {

using nlohmann::json;
using storage::JobOutcome;

// The lease of a part the sweep's own worker runs, renewed every third of it.
constexpr std::chrono::seconds kInProcessLease{60};
constexpr std::chrono::milliseconds kPartPoll{100};

JobOutcome endedOutcome(storage::JobState state, const std::string& error) {
  JobOutcome outcome;
  outcome.state = state;
  outcome.error = error;
  outcome.final_event_data = json{{"state", state}, {"error", error}}.dump();
  return outcome;
}

// Whether the sweep still wants its points: not finished, not cancelled. Read at most every
// 500 ms (each Ipopt iteration asks).
class SweepWatch {
 public:
  SweepWatch(storage::JobStore& jobs, std::int64_t sweep_id) : jobs_(jobs), sweep_id_(sweep_id) {}
  bool ended() {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(500)) return ended_;
    last_ = now;
    try {
      const auto sweep = jobs_.find(sweep_id_);
      ended_ = !sweep || sweep->terminal() || sweep->cancel_requested;
    } catch (const storage::StorageError& e) {
      if (!storage::isTransient(e)) throw;
    }
    return ended_;
  }

 private:
  storage::JobStore& jobs_;
  std::int64_t sweep_id_;
  std::chrono::steady_clock::time_point last_{};
  bool ended_ = false;
};

json pointSummary(const LtoResult& result, const api::SweepSpec& spec, int point, bool warm,
                  const std::string& vehicle_name) {
  json summary = ltoSummaryJson(result);
  summary["point"] = point;
  summary["values"] = api::sweepPointValues(spec, point);
  summary["warm_start"] = warm;
  summary["vehicle"] = vehicle_name;
  summary["solver_version"] = PITWALL_VERSION;
  return summary;
}

}  // namespace

JobOutcome runSweepPart(storage::JobStore& jobs, const storage::JobRecord& part, const Track& track,
                        const VehicleParams& vehicle, std::size_t memory_mib, bool lease_renewal) {
  if (!part.parent_job_id) throw std::runtime_error("sweep part without its sweep");
  const auto sweep = jobs.find(*part.parent_job_id);
  if (!sweep) throw std::runtime_error("the sweep of this part is missing");
  if (sweep->terminal()) {
    return endedOutcome(storage::JobState::Cancelled, "sweep " + std::to_string(sweep->id) +
                                                          " is " + toString(sweep->state) +
                                                          "; its part was not run");
  }
  const api::SweepSpec spec = api::sweepSpecFromJson(json::parse(sweep->options));
  const std::vector<int> chain = json::parse(part.options).at("points").get<std::vector<int>>();
  api::WorkerBounds bounds;
  bounds.memory_mib = memory_mib;
  storage::SweepPointStore points(jobs.database());
  std::set<int> done;
  for (const storage::SweepPointRecord& p : points.list(sweep->id)) {
    if (p.state == "solved") done.insert(p.point);
  }
  storage::ProgressWriter writer(jobs, part.id, part.attempts);
  SweepWatch watch(jobs, sweep->id);
  auto renewed = std::chrono::steady_clock::now();
  bool stale = false;
  const auto keepGoing = [&] {
    if (lease_renewal && std::chrono::steady_clock::now() - renewed > kInProcessLease / 3) {
      renewed = std::chrono::steady_clock::now();
      stale = stale || !jobs.renewLease(part.id, part.attempts, kInProcessLease);
    }
    return !stale && !writer.cancelRequested() && !watch.ended();
  };
  const LtoProgressCallback progress = [&](const LtoProgress&) { return keepGoing(); };
  LtoSolutionPoint previous;
  bool have_previous = false;
  int solved = 0;
  for (std::size_t k = 0; k < chain.size(); ++k) {
    const int point = chain[k];
    if (done.count(point)) {
      have_previous = false;  // its solution point was not kept: the next one starts cold
      ++solved;
      continue;
    }
    if (!keepGoing()) break;
    VehicleParams car = vehicle;
    json lto;
    api::applySweepPoint(spec, point, car, lto);
    LtoResult result;
    LtoSolutionPoint here;
    const bool warm = have_previous;
    try {
      const LtoOptions options = api::ltoOptionsFromJson(lto, track, bounds);
      result = warm ? continueLto(track, car, options, previous, progress, &here)
                    : solveLto(track, car, options, progress, &here);
    } catch (const std::exception& e) {
      result.status = LtoStatus::Failed;
      result.message = e.what();
    }
    if (result.status == LtoStatus::Cancelled) break;
    storage::SweepPointRecord record;
    record.sweep_job_id = sweep->id;
    record.point = point;
    record.part_job_id = part.id;
    record.state = result.solved() ? "solved" : "failed";
    if (result.solved()) record.lap_time_s = result.lap_time_s;
    record.summary = pointSummary(result, spec, point, warm, vehicle.name)
                         .dump(-1, ' ', false, json::error_handler_t::replace);
    const std::string line = result.solved() ? raceLineToJson(result).dump() : std::string();
    const bool stored = storage::retryOnBusy(
        [&] { return points.store(record, part.attempts, line, spec.points()); }, 10,
        std::chrono::milliseconds(200));
    if (!stored) return endedOutcome(storage::JobState::Cancelled, "the part's attempt ended");
    solved += result.solved() ? 1 : 0;
    have_previous = result.solved();
    if (have_previous) previous = std::move(here);
    const double fraction = static_cast<double>(k + 1) / static_cast<double>(chain.size());
    writer.write(fraction, "progress",
                 json{{"point", point},
                      {"points_done", k + 1},
                      {"points", chain.size()},
                      {"progress", fraction}}
                     .dump());
  }
  if (stale || writer.cancelRequested() || watch.ended()) {
    return endedOutcome(storage::JobState::Cancelled, "cancelled by request (or the sweep ended)");
  }
  JobOutcome outcome;
  outcome.state = storage::JobState::Succeeded;
  outcome.result = json{{"sweep_job_id", sweep->id},
                        {"points", chain},
                        {"solved", solved},
                        {"solver_version", PITWALL_VERSION}}
                       .dump();
  outcome.final_event_data = json{{"state", "succeeded"}, {"solved", solved}}.dump();
  return outcome;
}

JobOutcome runSweep(storage::JobStore& jobs, const storage::JobRecord& job, const Track& track,
                    const VehicleParams& vehicle, std::size_t memory_mib) {
  const api::SweepSpec spec = api::sweepSpecFromJson(json::parse(job.options));
  const std::string node = job.worker_node.value_or("");
  storage::ProgressWriter writer(jobs, job.id, job.attempts);
  for (;;) {
    if (writer.cancelRequested())
      return endedOutcome(storage::JobState::Cancelled, "cancelled by request");
    if (auto part = jobs.claimPart(job.id, node, kInProcessLease)) {
      JobOutcome outcome;
      try {
        outcome = runSweepPart(jobs, *part, track, vehicle, memory_mib, true);
      } catch (const std::exception& e) {
        outcome = endedOutcome(storage::JobState::Failed, std::string("worker error: ") + e.what());
      }
      storage::retryOnBusy([&] { return jobs.finish(part->id, part->attempts, outcome); }, 10,
                           std::chrono::milliseconds(200));
      continue;
    }
    bool open = false;
    for (const storage::JobRecord& part : jobs.parts(job.id)) open = open || !part.terminal();
    if (!open) break;
    // A part another worker runs; it stores its points itself.
    std::this_thread::sleep_for(kPartPoll);
  }
  const json table =
      api::sweepTableJson(job, spec, storage::SweepPointStore(jobs.database()).list(job.id));
  json summary = api::sweepSummaryJson(table);
  summary["vehicle"] = vehicle.name;
  summary["solver_version"] = PITWALL_VERSION;
  JobOutcome outcome;
  const int solved = table.at("solved").get<int>();
  const int pending = table.at("pending").get<int>();
  if (pending == 0 && solved > 0) {
    outcome.state = storage::JobState::Succeeded;
  } else {
    outcome.state = storage::JobState::Failed;
    std::string why;
    for (const storage::JobRecord& part : jobs.parts(job.id)) {
      if (part.state != storage::JobState::Succeeded && why.empty()) {
        why = "; part job " + std::to_string(part.id) + " " + toString(part.state) +
              (part.error ? ": " + *part.error : "");
      }
    }
    outcome.error = pending > 0 ? std::to_string(pending) + " of " + std::to_string(spec.points()) +
                                      " points have no result" + why
                                : "no point of the sweep solved";
  }
  outcome.result = summary.dump(-1, ' ', false, json::error_handler_t::replace);
  outcome.final_event_data = json{{"state", outcome.state},
                                  {"solved", solved},
                                  {"points", spec.points()},
                                  {"fastest", summary.at("fastest")},
                                  {"error", outcome.error ? json(*outcome.error) : json()}}
                                 .dump(-1, ' ', false, json::error_handler_t::replace);
  return outcome;
}

}  // namespace pitwall::server
