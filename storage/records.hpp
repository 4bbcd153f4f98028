#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "storage/job_state.hpp"

namespace pitwall::storage {

// Timestamps are ISO 8601 UTC with milliseconds, written by the database itself
// (Database::nowSql).

struct TrackRecord {
  std::int64_t id = 0;
  std::string name;
  std::string format;    // solver TrackFormat name, e.g. "fssim_yaml"
  std::string filename;  // as uploaded; the format detection's hint
  std::string source;    // the uploaded bytes, kept verbatim so nothing uploaded is lost
  std::string source_sha256;
  std::string facts;  // JSON: length, widths, curvature, points
  std::string created_at;
  // JSON drawing (centre line, edges, curvature) computed at upload; read by geometry() and
  // findWithSource() only.
  std::optional<std::string> geometry;
  // SHA-256 of the canonical bytes (storage/content_hash.hpp): the key under which an identical
  // upload finds this track. None for tracks stored before schema version 7.
  std::optional<std::string> content_sha256;
  std::string client;             // the quota key of the uploader (api/client_identity.hpp)
  std::int64_t stored_bytes = 0;  // source, facts and geometry: what the upload holds
};

struct VehicleRecord {
  std::int64_t id = 0;
  std::string name;
  std::string params;  // JSON in the docs/vehicle.md format, complete (every key)
  bool is_default = false;
  std::string created_at;
  std::string client;
  std::int64_t stored_bytes = 0;
  // An identified vehicle (an identify job's output): the vehicle it was identified from, the
  // log it was identified on and the job that did it. None for an uploaded vehicle.
  std::optional<std::int64_t> parent_vehicle_id;
  std::optional<std::int64_t> log_id;
  std::optional<std::int64_t> job_id;
};

// A driven run's log as uploaded (the simulator's log format, docs/identify.md): the input of
// an identify job.
struct LogRecord {
  std::int64_t id = 0;
  std::string name;
  std::string filename;
  std::string source;  // the uploaded bytes, verbatim; read by findWithSource() only
  std::string source_sha256;
  std::string facts;  // JSON: rows, columns, time span, largest s
  std::string client;
  std::int64_t stored_bytes = 0;
  std::string created_at;
};

// A job that fans out into sweep_part jobs and stores its points as sweep_points: a sweep, or a
// frontier (a sweep of the energy budget).
inline bool isSweepType(const std::string& type) {
  return type == "sweep" || type == "frontier";
}

// The job types a client queues; a sweep_part is queued by its sweep or frontier.
inline const std::vector<std::string>& submittableJobTypes() {
  static const std::vector<std::string> types = {"lto", "sim", "sweep", "frontier", "identify"};
  return types;
}

// Every type the jobs table holds. The schema's CHECK (the newest migration) lists the same; a
// storage contract test writes each on both engines.
inline const std::vector<std::string>& storedJobTypes() {
  static const std::vector<std::string> types = [] {
    std::vector<std::string> all = submittableJobTypes();
    all.push_back("sweep_part");
    return all;
  }();
  return types;
}

struct JobRecord {
  std::int64_t id = 0;
  std::string type;   // one of storedJobTypes()
  JobState state = JobState::Queued;
  std::int64_t track_id = 0;
  std::int64_t vehicle_id = 0;
  std::optional<std::int64_t> lto_job_id;         // the race line a sim job follows
  std::optional<std::int64_t> parent_job_id;      // the sweep a sweep_part job belongs to
  std::optional<std::int64_t> log_id;             // the log an identify job identifies from
  std::optional<std::int64_t> output_vehicle_id;  // the vehicle an identify job stored
  std::string client;                             // who queued it (api/client_identity.hpp)
  std::string options;                            // JSON object
  std::optional<std::string> idempotency_key;
  int attempts = 0;
  int max_attempts = 0;
  bool cancel_requested = false;
  std::optional<std::int64_t> worker_pid;
  std::optional<std::string> worker_node;  // the node of the latest attempt (--node-name)
  double progress = 0.0;                   // 0..1
  std::optional<std::string> error;
  std::optional<std::string> result;  // JSON summary once finished
  std::string created_at;
  std::optional<std::string> started_at;
  std::optional<std::string> finished_at;

  bool terminal() const { return isFinal(state); }
};

struct JobEvent {
  std::int64_t job_id = 0;
  std::int64_t seq = 0;  // 1, 2, ... per job, without gaps: the SSE id
  std::string kind;      // "queued", "started", "iteration", "lap", "progress", "requeued", ...
  std::string data;      // JSON object
  std::string created_at;
};

struct JobFile {
  std::string name;  // "raceline.tum", "raceline.csv", "raceline.json", "sim_log.csv"
  std::string content_type;
  std::string content;
  std::string sha256;
};

}  // namespace pitwall::storage
