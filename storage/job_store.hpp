#pragma once

#include <chrono>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "storage/database.hpp"
#include "storage/records.hpp"

namespace pitwall::storage {

struct NewJob {
  std::string type;
  std::int64_t track_id = 0;
  std::int64_t vehicle_id = 0;
  std::optional<std::int64_t> lto_job_id;
  std::optional<std::int64_t> log_id;  // identify jobs
  std::string options = "{}";
  int max_attempts = 3;
  std::optional<std::string> idempotency_key;
  std::string request_sha256;  // fingerprint of the request, to tell a retry from a new request
  std::string client;          // the quota key (api/client_identity.hpp); the queue is fair by it
  // At most this many of the client's jobs may be queued, this one and its parts included.
  std::optional<int> max_queued;
  // A sweep's part jobs (type sweep_part, parent_job_id this job), queued with it in one
  // transaction: the options of each.
  std::vector<std::string> part_options;
};

// The client has max_queued jobs queued already.
class QueueQuotaExceeded : public std::runtime_error {
 public:
  QueueQuotaExceeded(int queued, int limit)
      : std::runtime_error("queue quota exceeded"), queued_(queued), limit_(limit) {}
  int queued() const { return queued_; }
  int limit() const { return limit_; }

 private:
  int queued_;
  int limit_;
};

// The Idempotency-Key was used before for a different request.
class IdempotencyConflict : public std::runtime_error {
 public:
  IdempotencyConflict(std::int64_t job_id)
      : std::runtime_error("idempotency key reused for a different request"), job_id_(job_id) {}
  std::int64_t jobId() const { return job_id_; }

 private:
  std::int64_t job_id_;
};

struct JobFilter {
  std::optional<JobState> state;
  std::optional<std::string> type;
  std::optional<std::int64_t> track_id;
  std::optional<std::int64_t> vehicle_id;
};

// What a worker produces, written in one transaction with the final state.
struct JobOutcome {
  JobState state = JobState::Failed;  // one of the final states
  std::optional<std::string> error;
  std::optional<std::string> result;  // JSON summary
  std::vector<JobFile> files;
  std::vector<double> lap_times_s;
  std::string final_event_data = "{}";  // JSON object for the final SSE event
  // A vehicle the job made (an identify job's car), stored with the outcome or not at all, as the
  // job's output_vehicle_id; its job_id is set to the job's.
  std::optional<VehicleRecord> new_vehicle;
};

// Every state change of a job goes through here, each in one write transaction that also
// appends the job's event, so the database and the event stream never disagree.
class JobStore {
 public:
  explicit JobStore(Database& db) : db_(db) {}
  Database& database() { return db_; }

  // Returns the job and whether it was created now (false: an idempotent retry of an earlier
  // request with the same key and fingerprint). Throws IdempotencyConflict, QueueQuotaExceeded.
  // Atomic on both engines: requests racing with one new key create one job (the others replay
  // it), and the queue quota counts under a lock on the client.
  std::pair<JobRecord, bool> create(const NewJob& job);
  std::optional<JobRecord> find(std::int64_t id);
  // Newest first; `before_id` is the cursor (the last id of the previous page).
  std::vector<JobRecord> list(const JobFilter& filter, std::optional<std::int64_t> before_id,
                              int limit);

  // Takes the next queued job: state running, attempts + 1. Fair across clients: the job with
  // the lowest turn (create() gives a client's jobs consecutive turns from the queue's head), so
  // clients take turns, a client with thousands queued delays another's job by at most one of
  // its own, and each client's jobs run in the order it queued them. One index range scan. The
  // claim is one UPDATE ... RETURNING (on PostgreSQL over a SELECT ... FOR UPDATE SKIP LOCKED, so
  // claimers on many nodes pass over each other's rows instead of queueing on them): no two
  // supervisors or threads can ever take the same job. `node` becomes the job's worker_node; the
  // lease holds for `lease` unless renewed.
  std::optional<JobRecord> claimNext(const std::string& node = "",
                                     std::chrono::milliseconds lease = std::chrono::seconds(30));
  // The same for the next queued part of sweep `parent_id` only: what the sweep's own worker
  // takes on while parts are left, so a sweep never waits for a free worker.
  std::optional<JobRecord> claimPart(std::int64_t parent_id, const std::string& node,
                                     std::chrono::milliseconds lease);
  // A sweep's parts, in id order.
  std::vector<JobRecord> parts(std::int64_t parent_id);
  // Extends the lease of a running attempt; false when the attempt is no longer running (another
  // node re-queued it after the lease ran out): its worker must stop.
  bool renewLease(std::int64_t id, int attempt, std::chrono::milliseconds lease);
  // Every running job whose lease has passed goes through requeueOrFail (its node died or lost
  // the database for longer than the lease). Any node may call this. Returns how many.
  int requeueExpiredLeases();
  void setWorkerPid(std::int64_t id, std::int64_t pid);

  // The guard (state running and this attempt) makes a late write of a worker whose job was
  // requeued, cancelled or timed out a no-op: returns false then.
  bool finish(std::int64_t id, int attempt, const JobOutcome& outcome);
  bool recordProgress(std::int64_t id, int attempt, double progress, const std::string& kind,
                      const std::string& data);

  // Queued: cancelled at once. Running: flags it for the supervisor, which stops the worker.
  // Finished: unchanged. A sweep's unfinished parts go the same way. Returns the job after the
  // call, nullopt if unknown.
  std::optional<JobRecord> requestCancel(std::int64_t id);
  std::vector<JobRecord> runningWithCancelRequest();

  // A worker died or the server restarted under a running attempt: cancelled when a cancel was
  // requested, else back to queued while attempts remain, else failed with the reason. No-op
  // (false) when the attempt is no longer running, or, with `only_if_lease_expired`, when its
  // lease was renewed in the meantime.
  bool requeueOrFail(std::int64_t id, int attempt, const std::string& reason,
                     bool only_if_lease_expired = false);
  // Graceful shutdown: back to queued without spending the attempt (cancelled when requested).
  void handBack(std::int64_t id, int attempt, const std::string& reason);
  // At start-up: every job left running by this node's previous process (worker_node = `node`,
  // or none recorded), and any queued job with the cancel flag, which claimNext would never take.
  // Other nodes' jobs are theirs until their leases run out. Returns how many were running.
  int recoverInterrupted(const std::string& node = "");

  std::map<std::string, int> countByState();
  // Wall time from start to finish of the succeeded and failed jobs of a type, in seconds.
  std::vector<double> finishedDurations(const std::string& type);
  std::vector<JobEvent> eventsAfter(std::int64_t id, std::int64_t after_seq, int limit);
  std::optional<JobFile> file(std::int64_t id, const std::string& name);
  // The newest succeeded LTO job for a track and vehicle.
  std::optional<JobRecord> latestSucceededLto(std::int64_t track_id, std::int64_t vehicle_id);

  // Lap times of finished jobs (LTO: one "lap"; sim: every lap), for the nightly comparison.
  struct LapTimeRow {
    std::int64_t job_id;
    std::string type;
    std::int64_t track_id;
    std::int64_t vehicle_id;
    int lap;
    double lap_time_s;
    std::string finished_at;
  };
  std::vector<LapTimeRow> lapTimes(std::optional<std::int64_t> track_id,
                                   std::optional<std::int64_t> vehicle_id, int limit);

 private:
  // In the caller's write transaction: the job, its row locked until the transaction ends (on
  // PostgreSQL; SQLite's write lock already covers the whole file).
  std::optional<JobRecord> findLocked(std::int64_t id);
  // In the caller's transaction: the job the key already names, if any (IdempotencyConflict
  // for another request).
  std::optional<std::pair<JobRecord, bool>> replay(const NewJob& job);
  // In the caller's transaction: state cancelled with the reason, and the final event.
  void markCancelled(std::int64_t id, const std::string& reason);
  // In the caller's transaction: the claim of the first queued job that `where` selects.
  std::optional<JobRecord> claimWhere(const std::string& where, std::optional<std::int64_t> bound,
                                      const std::string& node, std::chrono::milliseconds lease);
  void cancelInTransaction(std::int64_t id);
  std::int64_t insertQueued(const NewJob& job, const std::string& type, const std::string& options,
                            std::optional<std::int64_t> parent_id);
  std::int64_t appendEvent(std::int64_t id, const std::string& kind, const std::string& data);
  friend class SweepPointStore;  // a point's event goes on the sweep's stream
  Database& db_;
};

}  // namespace pitwall::storage
