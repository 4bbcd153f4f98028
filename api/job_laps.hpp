#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/analysis/driven_laps.hpp"
#include "storage/job_store.hpp"

namespace pitwall::api {

// The laps of a job, as the lap analysis and the comparison read them: a succeeded LTO job's
// race line is one lap (its exported points), a finished sim job's log (or an uploaded log of
// the car) as many as it drove. Every lap is on the track's centre-line s.
struct JobLaps {
  std::optional<storage::JobRecord> job;  // none for an uploaded log
  std::string kind;                       // "lto" | "sim" | "log"
  nlohmann::json result;                  // the job's result summary (null for a log)
  double track_length_m = 0.0;
  std::int64_t track_id = 0;
  std::int64_t vehicle_id = 0;
  std::vector<DrivenLap> laps;
  bool has_solve_time = false;
  // The LTO job whose race line the laps are measured against: the job itself for an LTO, the
  // one a sim drove (or a log is uploaded for), and its line as one lap.
  storage::JobRecord plan_job;
  DrivenLap plan;
};

// A race line JSON as the worker stores it (raceline.json) as one complete lap of its points;
// std::invalid_argument naming what is missing.
DrivenLap lapOfRaceLineJson(const nlohmann::json& line);

// The succeeded LTO job `id` with its race line; ApiError naming `parameter` otherwise (404
// unknown, 422 not_an_lto_job, 409 lto_not_succeeded).
storage::JobRecord succeededLtoJob(storage::JobStore& jobs, std::int64_t id,
                                   const std::string& parameter);

// The laps of job `id`: a succeeded LTO job, or a finished sim job with a stored log. ApiError
// naming `parameter`: 404 unknown, 409 lto_not_succeeded / job_not_finished.
JobLaps lapsOfJob(storage::JobStore& jobs, std::int64_t id, const std::string& parameter);

// The laps of an uploaded log (CSV in the sim log's format) driven on LTO job `lto_job_id`'s
// race line: 400 unreadable_log naming the line otherwise.
JobLaps lapsOfLog(storage::JobStore& jobs, const std::string& csv, std::int64_t lto_job_id);

// Which lap ?<parameter>= asks for (1-based), by default the fastest complete one (else the
// last); 400 invalid_parameter for one the job does not have, 422 lap_not_completed when
// `complete` is required and the lap did not finish.
std::size_t chosenLap(const JobLaps& laps, std::optional<std::int64_t> requested,
                      const std::string& parameter, bool complete);

}  // namespace pitwall::api
