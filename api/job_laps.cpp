#include "api/job_laps.hpp"

#include <stdexcept>

#include "api/log_handlers.hpp"
#include "api/problem.hpp"
#include "api/result_handlers.hpp"

namespace pitwall::api {

namespace {

using nlohmann::json;

ApiError parameterProblem(int status, const std::string& type, const std::string& title,
                          const std::string& parameter, const std::string& detail,
                          json extra = json::object()) {
  extra["parameter"] = parameter;
  return ApiError(status, type, title, detail, std::move(extra));
}

double number(const json& point, const char* key, std::size_t index) {
  const auto it = point.find(key);
  if (it == point.end() || !it->is_number()) {
    throw std::invalid_argument("race line point " + std::to_string(index) + " has no number \"" +
                                key + "\"");
  }
  return it->get<double>();
}

json storedJson(const std::optional<std::string>& text) {
  return text ? json::parse(*text, nullptr, false) : json();
}

// The plan: the LTO job's stored race line as one lap, and the track length it was solved on.
void readPlan(storage::JobStore& jobs, const storage::JobRecord& lto, JobLaps& out) {
  const auto file = jobs.file(lto.id, kRaceLineJsonFile);
  if (!file) {
    throw ApiError(404, "no_result", "No race line",
                   "job " + std::to_string(lto.id) + " stored no JSON race line");
  }
  try {
    const json line = json::parse(file->content);
    out.plan = lapOfRaceLineJson(line);
    out.track_length_m = line.at("track_length_m").get<double>();
  } catch (const std::exception& e) {
    // Stored race lines are the server's own output: one that does not read is its fault.
    throw ApiError(500, "stored_result_unreadable", "Stored race line unreadable",
                   "the race line of job " + std::to_string(lto.id) + ": " + e.what());
  }
  out.plan_job = lto;
  out.track_id = lto.track_id;
}

void readLog(const std::string& csv, JobLaps& out) {
  const DrivenLog log = parseDrivenLog(csv, out.track_length_m);
  out.has_solve_time = log.has_solve_time;
  out.laps = splitDrivenLaps(log, out.track_length_m);
}

}  // namespace

DrivenLap lapOfRaceLineJson(const json& line) {
  if (!line.is_object() || !line.contains("points") || !line.at("points").is_array()) {
    throw std::invalid_argument("the race line has no \"points\" array");
  }
  const auto lap_time = line.find("lap_time_s");
  if (lap_time == line.end() || !lap_time->is_number()) {
    throw std::invalid_argument("the race line has no lap_time_s");
  }
  DrivenLap lap;
  lap.number = 1;
  lap.complete = true;
  lap.lap_time_s = lap_time->get<double>();
  std::size_t i = 0;
  for (const json& p : line.at("points")) {
    LapSample q;
    q.s_m = number(p, "s", i);
    q.time_s = number(p, "time", i);
    q.vx = number(p, "vx", i);
    q.vy = number(p, "vy", i);
    q.r = number(p, "r", i);
    q.delta = number(p, "delta", i);
    q.T = number(p, "T", i);
    q.n = number(p, "n", i);
    q.ax = number(p, "ax", i);
    q.ay = number(p, "ay", i);
    q.x = number(p, "x", i);
    q.y = number(p, "y", i);
    lap.samples.push_back(q);
    ++i;
  }
  if (lap.samples.size() < 2) throw std::invalid_argument("the race line has fewer than 2 points");
  return lap;
}

storage::JobRecord succeededLtoJob(storage::JobStore& jobs, std::int64_t id,
                                   const std::string& parameter) {
  const auto job = jobs.find(id);
  if (!job) {
    throw parameterProblem(404, "not_found", "Not found", parameter,
                           parameter + ": no job with id " + std::to_string(id));
  }
  if (job->type != "lto") {
    throw parameterProblem(422, "not_an_lto_job", "Not an LTO job", parameter,
                           parameter + ": job " + std::to_string(job->id) + " is a " + job->type +
                               " job; name the LTO job whose race line it drove");
  }
  if (job->state != storage::JobState::Succeeded) {
    throw parameterProblem(409, "lto_not_succeeded", "LTO job has no race line", parameter,
                           parameter + ": job " + std::to_string(job->id) + " is " +
                               toString(job->state) + "; only succeeded LTO jobs have a race line",
                           json{{"state", job->state}});
  }
  return *job;
}

JobLaps lapsOfJob(storage::JobStore& jobs, std::int64_t id, const std::string& parameter) {
  const auto job = jobs.find(id);
  if (!job) {
    throw parameterProblem(404, "not_found", "Not found", parameter,
                           parameter + ": no job with id " + std::to_string(id));
  }
  JobLaps out;
  out.job = *job;
  out.kind = job->type;
  out.result = storedJson(job->result);
  out.vehicle_id = job->vehicle_id;
  if (job->type == "lto") {
    readPlan(jobs, succeededLtoJob(jobs, id, parameter), out);
    out.laps.push_back(out.plan);
    return out;
  }
  if (!job->terminal()) {
    throw parameterProblem(409, "job_not_finished", "Job not finished", parameter,
                           parameter + ": job " + std::to_string(job->id) + " is " +
                               toString(job->state) + "; its laps can be read once it has finished",
                           json{{"state", job->state}});
  }
  const auto log = jobs.file(job->id, kSimLogFile);
  if (!log) {
    throw parameterProblem(404, "no_result", "No log", parameter,
                           parameter + ": job " + std::to_string(job->id) + " is " +
                               toString(job->state) + " and stored no log");
  }
  readPlan(jobs, succeededLtoJob(jobs, job->lto_job_id.value_or(0), "lto_job_id"), out);
  try {
    readLog(log->content, out);
  } catch (const std::exception& e) {
    throw ApiError(500, "stored_result_unreadable", "Stored log unreadable",
                   "the log of job " + std::to_string(job->id) + ": " + e.what());
  }
  // The simulator ends a run in the step that completes its last lap, before it logs a row past
  // the line, so the log alone leaves that lap unfinished: the simulator's own lap times (its
  // timer saw the crossing inside the step) say which laps finished and in what time.
  const json times = out.result.is_object() ? out.result.value("lap_times_s", json::array())
                                            : json::array();
  for (std::size_t i = 0; i < out.laps.size() && i < times.size(); ++i) {
    DrivenLap& lap = out.laps[i];
    if (lap.complete || !times[i].is_number()) continue;
    const double time = times[i].get<double>();
    if (lap.samples.empty() || !(time >= lap.samples.back().time_s)) continue;
    lap.complete = true;
    lap.lap_time_s = time;
  }
  return out;
}

JobLaps lapsOfLog(storage::JobStore& jobs, const std::string& csv, std::int64_t lto_job_id) {
  JobLaps out;
  out.kind = "log";
  const storage::JobRecord lto = succeededLtoJob(jobs, lto_job_id, "lto_job_id");
  out.vehicle_id = lto.vehicle_id;
  readPlan(jobs, lto, out);
  try {
    readLog(csv, out);
  } catch (const DrivenLogError& e) {
    throw unreadableLog(e);
  }
  if (out.laps.empty()) {
    throw ApiError(422, "no_lap", "No lap in the log",
                   "the log never crosses the start line of track " + std::to_string(out.track_id) +
                       " after its start (s = 0 at the line)");
  }
  return out;
}

std::size_t chosenLap(const JobLaps& laps, std::optional<std::int64_t> requested,
                      const std::string& parameter, bool complete) {
  if (laps.laps.empty()) {
    throw parameterProblem(422, "no_lap", "No lap", parameter,
                           parameter + ": the run ended before it began a timed lap");
  }
  std::size_t index = laps.laps.size() - 1;
  if (requested) {
    if (*requested < 1 || *requested > static_cast<std::int64_t>(laps.laps.size())) {
      throw parameterProblem(400, "invalid_parameter", "Invalid query parameter", parameter,
                             parameter + " must be a lap from 1 to " +
                                 std::to_string(laps.laps.size()) + ", got " +
                                 std::to_string(*requested));
    }
    index = static_cast<std::size_t>(*requested - 1);
  } else {
    for (std::size_t i = 0; i < laps.laps.size(); ++i) {
      const DrivenLap& lap = laps.laps[i];
      if (lap.complete &&
          (!laps.laps[index].complete || lap.lap_time_s < laps.laps[index].lap_time_s)) {
        index = i;
      }
    }
  }
  if (complete && !laps.laps[index].complete) {
    throw parameterProblem(422, "lap_not_completed", "Lap not completed", parameter,
                           parameter + ": lap " + std::to_string(index + 1) +
                               " did not finish; only complete laps have a lap time to compare");
  }
  return index;
}

}  // namespace pitwall::api
