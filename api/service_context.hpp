#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>

#include "api/client_quotas.hpp"
#include "api/event_stream_slots.hpp"
#include "api/job_options.hpp"
#include "api/job_wakeups.hpp"
#include "api/track_summary.hpp"
#include "storage/database.hpp"

namespace pitwall::api {

struct ServiceLimits {
  std::size_t max_body_bytes = 16u << 20;  // uploads larger than this get 413
  int max_open_streams = 32;               // SSE streams beyond this get 503 + Retry-After
  int default_max_attempts = 3;            // worker deaths tolerated per job
  int page_limit_max = 200;
  // How often a stream re-reads the events table when nothing wakes it: always on SQLite (the
  // events come from worker processes), on PostgreSQL while its listener is down.
  std::chrono::milliseconds stream_poll{100};
  // How long one event stream stays open (--max-stream-s): then the server ends it and the
  // client resumes with Last-Event-ID, so a stream on a job that never runs holds no thread for
  // ever.
  std::chrono::seconds max_stream_duration{600};
  ClientQuotas quotas;
  WorkerBounds worker;  // what a job's options may ask of a worker
};

// What the handlers share: where the database is, limits, and how to wake the job supervisor.
// Each thread gets its own connection (SQLite file or PostgreSQL URL), opened on first use.
class ServiceContext {
 public:
  ServiceContext(std::string db_path, ServiceLimits limits);

  storage::Database& db();  // this thread's connection
  const ServiceLimits& limits() const { return limits_; }
  const std::string& dbPath() const { return db_path_; }
  std::int64_t defaultVehicleId() const { return default_vehicle_id_; }

  void setJobQueuedHook(std::function<void()> hook) { job_queued_ = std::move(hook); }
  void jobQueued() const {
    if (job_queued_) job_queued_();
  }
  // Uploads are parsed and smoothed by the summarizer the server installs (a child process
  // under a budget); without one, in this thread.
  void setTrackSummarizer(TrackSummarizer summarizer) { summarizer_ = std::move(summarizer); }
  TrackSummary summarizeTrack(const std::string& content, const std::string& filename) const {
    return summarizer_ ? summarizer_(content, filename) : api::summarizeTrack(content, filename);
  }
  // Woken by the PostgreSQL listener when a job has new events (not at all on SQLite).
  JobWakeups& jobWakeups() { return job_wakeups_; }
  EventStreamSlots& streamSlots() { return stream_slots_; }
  std::atomic<int>& runningWorkers() { return running_workers_; }
  int workerCount() const { return worker_count_; }
  void setWorkerCount(int n) { worker_count_ = n; }

 private:
  std::string db_path_;
  ServiceLimits limits_;
  std::int64_t default_vehicle_id_ = 0;
  std::function<void()> job_queued_;
  TrackSummarizer summarizer_;
  JobWakeups job_wakeups_;
  EventStreamSlots stream_slots_;
  std::atomic<int> running_workers_{0};
  int worker_count_ = 0;
};

}  // namespace pitwall::api
