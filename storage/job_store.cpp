#include "storage/job_store.hpp"

#include "storage/client_usage.hpp"
#include "storage/vehicle_store.hpp"

#include <stdexcept>
#include <string>

namespace pitwall::storage {

namespace {

constexpr const char* kJobColumns =
    "id, type, state, track_id, vehicle_id, lto_job_id, options, idempotency_key, attempts, "
    "max_attempts, cancel_requested, worker_pid, progress, error, result, created_at, started_at, "
    "finished_at, worker_node, parent_job_id, log_id, output_vehicle_id, client";

JobRecord readJob(const Statement& st) {
  JobRecord j;
  j.id = st.columnInt(0);
  j.type = st.columnText(1);
  const std::string state = st.columnText(2);
  const std::optional<JobState> parsed = parseJobState(state);
  if (!parsed) {
    throw StorageError(Failure::Other,
                       "job " + std::to_string(j.id) + " has the unknown state '" + state + "'");
  }
  j.state = *parsed;
  j.track_id = st.columnInt(3);
  j.vehicle_id = st.columnInt(4);
  j.lto_job_id = st.columnOptionalInt(5);
  j.options = st.columnText(6);
  j.idempotency_key = st.columnOptionalText(7);
  j.attempts = static_cast<int>(st.columnInt(8));
  j.max_attempts = static_cast<int>(st.columnInt(9));
  j.cancel_requested = st.columnInt(10) != 0;
  j.worker_pid = st.columnOptionalInt(11);
  j.progress = st.columnDouble(12);
  j.error = st.columnOptionalText(13);
  j.result = st.columnOptionalText(14);
  j.created_at = st.columnText(15);
  j.started_at = st.columnOptionalText(16);
  j.finished_at = st.columnOptionalText(17);
  j.worker_node = st.columnOptionalText(18);
  j.parent_job_id = st.columnOptionalInt(19);
  j.log_id = st.columnOptionalInt(20);
  j.output_vehicle_id = st.columnOptionalInt(21);
  j.client = st.columnText(22);
  return j;
}

std::string select(const std::string& where) {
  return std::string("SELECT ") + kJobColumns + " FROM jobs " + where;
}

std::string quoteJson(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

std::int64_t JobStore::appendEvent(std::int64_t id, const std::string& kind,
                                   const std::string& data) {
  Statement seq = db_.prepare(
      "UPDATE jobs SET next_event_seq = next_event_seq + 1 WHERE id = ? "
      "RETURNING next_event_seq - 1");
  seq.bind(1, id);
  if (!seq.step()) throw StorageError(Failure::Other, "job " + std::to_string(id) + " vanished");
  const std::int64_t n = seq.columnInt(0);
  seq.run();
  Statement st = db_.prepare(
      std::string("INSERT INTO job_events (job_id, seq, kind, data, created_at) VALUES (?,?,?,?,") +
      db_.nowSql() + ")");
  st.bind(1, id).bind(2, n).bind(3, kind).bind(4, data);
  st.run();
  return n;
}

void JobStore::markCancelled(std::int64_t id, const std::string& reason) {
  Statement st =
      db_.prepare(std::string("UPDATE jobs SET state = 'cancelled', cancel_requested = 1, "
                              "worker_pid = NULL, error = ?, finished_at = ") +
                  db_.nowSql() + " WHERE id = ?");
  st.bind(1, reason).bind(2, id);
  st.run();
  appendEvent(id, "cancelled", "{\"state\":\"cancelled\",\"reason\":" + quoteJson(reason) + "}");
}

std::optional<std::pair<JobRecord, bool>> JobStore::replay(const NewJob& job) {
  Statement st = db_.prepare("SELECT id, request_sha256 FROM jobs WHERE idempotency_key = ?");
  st.bind(1, *job.idempotency_key);
  if (!st.step()) return std::nullopt;
  const std::int64_t id = st.columnInt(0);
  if (st.columnText(1) != job.request_sha256) throw IdempotencyConflict(id);
  return std::make_pair(*find(id), false);
}

std::int64_t JobStore::insertQueued(const NewJob& job, const std::string& type,
                                    const std::string& options,
                                    std::optional<std::int64_t> parent_id) {
  // A request racing this one with the same new key inserts first: ON CONFLICT waits for it to
  // commit, inserts nothing, and the key's job is then the one to replay (0 here).
  // The job's turn (start-time fair queuing): one after its client's last queued job, or, for a
  // client with none queued, the queue's head, so clients take turns; above every turn so far
  // when the queue is empty (ids only grow, and no turn is larger than its job's id).
  Statement st = db_.prepare(
      std::string("INSERT INTO jobs (type, state, track_id, vehicle_id, lto_job_id, options, "
                  "idempotency_key, request_sha256, max_attempts, client, parent_job_id, log_id, "
                  "turn, created_at) VALUES (?1, 'queued', ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, "
                  "?11, "
                  "COALESCE((SELECT MAX(turn) + 1 FROM jobs WHERE client = ?9 AND state = "
                  "'queued'), (SELECT MIN(turn) FROM jobs WHERE state = 'queued'), (SELECT "
                  "COALESCE(MAX(id), 0) + 1 FROM jobs)), ") +
      db_.nowSql() + ") ON CONFLICT (idempotency_key) DO NOTHING RETURNING id");
  const bool part = parent_id.has_value();
  st.bind(1, type).bind(2, job.track_id).bind(3, job.vehicle_id).bind(4, job.lto_job_id);
  st.bind(5, options).bind(6, part ? std::nullopt : job.idempotency_key);
  st.bind(7, job.request_sha256).bind(8, job.max_attempts).bind(9, job.client);
  st.bind(10, parent_id).bind(11, part ? std::nullopt : job.log_id);
  if (!st.step()) return 0;
  const std::int64_t id = st.columnInt(0);
  st.run();
  appendEvent(id, "queued", "{\"state\":\"queued\"}");
  return id;
}

std::pair<JobRecord, bool> JobStore::create(const NewJob& job) {
  WriteTransaction tx(db_);
  if (job.idempotency_key) {
    if (auto earlier = replay(job)) return *earlier;
  }
  if (job.max_queued) {
    db_.lockName("queue:" + job.client);
    const int queued = ClientUsage(db_).queuedJobs(job.client);
    const int adding = 1 + static_cast<int>(job.part_options.size());
    if (queued + adding > *job.max_queued) throw QueueQuotaExceeded(queued, *job.max_queued);
  }
  const std::int64_t id = insertQueued(job, job.type, job.options, std::nullopt);
  if (id == 0) {
    auto earlier = replay(job);
    if (!earlier) throw StorageError(Failure::Other, "job with a conflicting key vanished");
    return *earlier;
  }
  for (const std::string& options : job.part_options) insertQueued(job, "sweep_part", options, id);
  tx.commit();
  return {*find(id), true};
}

std::optional<JobRecord> JobStore::find(std::int64_t id) {
  Statement st = db_.prepare(select("WHERE id = ?"));
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return readJob(st);
}

std::optional<JobRecord> JobStore::findLocked(std::int64_t id) {
  Statement st = db_.prepare(select("WHERE id = ?") + db_.lockRowsSql());
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return readJob(st);
}

std::vector<JobRecord> JobStore::list(const JobFilter& filter,
                                      std::optional<std::int64_t> before_id, int limit) {
  Statement st =
      db_.prepare(select("WHERE (?1 IS NULL OR state = ?1) AND (?2 IS NULL OR type = ?2) AND "
                         "(?3 IS NULL OR track_id = ?3) AND (?4 IS NULL OR vehicle_id = ?4) AND "
                         "(?5 IS NULL OR id < ?5) ORDER BY id DESC LIMIT ?6"));
  std::optional<std::string> state;
  if (filter.state) state = toString(*filter.state);
  st.bind(1, state).bind(2, filter.type).bind(3, filter.track_id);
  st.bind(4, filter.vehicle_id).bind(5, before_id).bind(6, limit);
  std::vector<JobRecord> out;
  while (st.step()) out.push_back(readJob(st));
  return out;
}

std::optional<JobRecord> JobStore::claimWhere(const std::string& where,
                                              std::optional<std::int64_t> bound,
                                              const std::string& node,
                                              std::chrono::milliseconds lease) {
  Statement st = db_.prepare(std::string("UPDATE jobs SET state = 'running', attempts = attempts "
                                         "+ 1, worker_pid = NULL, progress = 0, worker_node = ?1, "
                                         "lease_until_ms = ") +
                             db_.epochMsSql() + " + ?2, started_at = " + db_.nowSql() +
                             " WHERE id = (SELECT id FROM jobs WHERE state = 'queued' AND "
                             "cancel_requested = 0" +
                             where + " ORDER BY turn, id LIMIT 1" + db_.lockRowsSkipLockedSql() +
                             ") RETURNING id");
  st.bind(1, node).bind(2, static_cast<std::int64_t>(lease.count()));
  if (bound) st.bind(3, *bound);
  if (!st.step()) return std::nullopt;
  const std::int64_t id = st.columnInt(0);
  st.run();
  JobRecord job = *find(id);
  appendEvent(id, "started",
              "{\"state\":\"running\",\"attempt\":" + std::to_string(job.attempts) + "}");
  return job;
}

std::optional<JobRecord> JobStore::claimNext(const std::string& node,
                                             std::chrono::milliseconds lease) {
  WriteTransaction tx(db_);
  std::optional<JobRecord> job = claimWhere("", std::nullopt, node, lease);
  tx.commit();
  return job;
}

std::optional<JobRecord> JobStore::claimPart(std::int64_t parent_id, const std::string& node,
                                             std::chrono::milliseconds lease) {
  WriteTransaction tx(db_);
  std::optional<JobRecord> job = claimWhere(" AND parent_job_id = ?3", parent_id, node, lease);
  tx.commit();
  return job;
}

std::vector<JobRecord> JobStore::parts(std::int64_t parent_id) {
  Statement st = db_.prepare(select("WHERE parent_job_id = ? ORDER BY id"));
  st.bind(1, parent_id);
  std::vector<JobRecord> out;
  while (st.step()) out.push_back(readJob(st));
  return out;
}

bool JobStore::renewLease(std::int64_t id, int attempt, std::chrono::milliseconds lease) {
  Statement st = db_.prepare(std::string("UPDATE jobs SET lease_until_ms = ") + db_.epochMsSql() +
                             " + ? WHERE id = ? AND state = 'running' AND attempts = ?");
  st.bind(1, static_cast<std::int64_t>(lease.count())).bind(2, id).bind(3, attempt);
  st.run();
  return db_.changes() > 0;
}

int JobStore::requeueExpiredLeases() {
  struct Expired {
    std::int64_t id;
    int attempt;
    std::string node;
  };
  std::vector<Expired> expired;
  {
    Statement st = db_.prepare(std::string("SELECT id, attempts, worker_node FROM jobs WHERE "
                                           "state = 'running' AND lease_until_ms < ") +
                               db_.epochMsSql());
    while (st.step()) {
      expired.push_back({st.columnInt(0), static_cast<int>(st.columnInt(1)),
                         st.columnOptionalText(2).value_or("?")});
    }
  }
  int requeued = 0;
  for (const Expired& e : expired) {
    // requeueOrFail re-reads the row under its lock: a lease renewed meanwhile is left alone.
    if (requeueOrFail(e.id, e.attempt,
                      "the lease of worker node " + e.node + " ran out (the node stopped)", true)) {
      ++requeued;
    }
  }
  return requeued;
}

void JobStore::setWorkerPid(std::int64_t id, std::int64_t pid) {
  Statement st = db_.prepare("UPDATE jobs SET worker_pid = ? WHERE id = ?");
  st.bind(1, pid).bind(2, id);
  st.run();
}

bool JobStore::finish(std::int64_t id, int attempt, const JobOutcome& outcome) {
  if (!isFinal(outcome.state)) {
    throw std::invalid_argument("a job's outcome must be a final state, not " +
                                toString(outcome.state));
  }
  WriteTransaction tx(db_);
  Statement st = db_.prepare(
      std::string("UPDATE jobs SET state = ?, error = ?, result = ?, progress = CASE WHEN ? = "
                  "'succeeded' THEN 1 ELSE progress END, finished_at = ") +
      db_.nowSql() + " WHERE id = ? AND state = 'running' AND attempts = ?");
  const std::string state = toString(outcome.state);
  st.bind(1, state).bind(2, outcome.error).bind(3, outcome.result);
  st.bind(4, state).bind(5, id).bind(6, attempt);
  st.run();
  if (db_.changes() == 0) return false;
  if (outcome.new_vehicle) {
    VehicleRecord vehicle = *outcome.new_vehicle;
    vehicle.job_id = id;
    const std::int64_t vehicle_id = VehicleStore(db_).insertInTransaction(vehicle);
    Statement link = db_.prepare("UPDATE jobs SET output_vehicle_id = ? WHERE id = ?");
    link.bind(1, vehicle_id).bind(2, id);
    link.run();
  }
  for (const JobFile& f : outcome.files) {
    Statement ins = db_.prepare(
        "INSERT INTO job_files (job_id, name, content_type, content, sha256) VALUES (?, ?, ?, ?, "
        "?) ON CONFLICT (job_id, name) DO UPDATE SET content_type = excluded.content_type, "
        "content = excluded.content, sha256 = excluded.sha256");
    ins.bind(1, id).bind(2, f.name).bind(3, f.content_type).bindBlob(4, f.content);
    ins.bind(5, f.sha256);
    ins.run();
  }
  for (std::size_t lap = 0; lap < outcome.lap_times_s.size(); ++lap) {
    Statement ins = db_.prepare(
        "INSERT INTO lap_times (job_id, lap, lap_time_s) VALUES (?, ?, ?) ON CONFLICT "
        "(job_id, lap) DO UPDATE SET lap_time_s = excluded.lap_time_s");
    ins.bind(1, id).bind(2, static_cast<std::int64_t>(lap + 1)).bind(3, outcome.lap_times_s[lap]);
    ins.run();
  }
  appendEvent(id, state, outcome.final_event_data);
  tx.commit();
  return true;
}

bool JobStore::recordProgress(std::int64_t id, int attempt, double progress,
                              const std::string& kind, const std::string& data) {
  WriteTransaction tx(db_);
  Statement st = db_.prepare(
      "UPDATE jobs SET progress = ? WHERE id = ? AND state = 'running' AND attempts = ?");
  st.bind(1, progress).bind(2, id).bind(3, attempt);
  st.run();
  if (db_.changes() == 0) return false;
  appendEvent(id, kind, data);
  tx.commit();
  return true;
}

void JobStore::cancelInTransaction(std::int64_t id) {
  std::optional<JobRecord> job = findLocked(id);
  if (!job) return;
  if (job->state == JobState::Queued) {
    markCancelled(id, "cancelled by request");
  } else if (job->state == JobState::Running) {
    Statement st = db_.prepare("UPDATE jobs SET cancel_requested = 1 WHERE id = ?");
    st.bind(1, id);
    st.run();
  }
}

std::optional<JobRecord> JobStore::requestCancel(std::int64_t id) {
  WriteTransaction tx(db_);
  if (!findLocked(id)) return std::nullopt;
  cancelInTransaction(id);
  std::vector<std::int64_t> open_parts;
  {
    Statement st = db_.prepare(
        "SELECT id FROM jobs WHERE parent_job_id = ? AND state IN ('queued', 'running') "
        "ORDER BY id");
    st.bind(1, id);
    while (st.step()) open_parts.push_back(st.columnInt(0));
  }
  for (const std::int64_t part : open_parts) cancelInTransaction(part);
  tx.commit();
  return find(id);
}

std::vector<JobRecord> JobStore::runningWithCancelRequest() {
  Statement st = db_.prepare(select("WHERE state = 'running' AND cancel_requested = 1"));
  std::vector<JobRecord> out;
  while (st.step()) out.push_back(readJob(st));
  return out;
}

bool JobStore::requeueOrFail(std::int64_t id, int attempt, const std::string& reason,
                             bool only_if_lease_expired) {
  WriteTransaction tx(db_);
  std::optional<JobRecord> job = findLocked(id);
  if (!job || job->state != JobState::Running || job->attempts != attempt) return false;
  if (only_if_lease_expired) {
    Statement st = db_.prepare(std::string("SELECT CASE WHEN lease_until_ms < ") +
                               db_.epochMsSql() + " THEN 1 ELSE 0 END FROM jobs WHERE id = ?");
    st.bind(1, id);
    if (!st.step() || st.columnInt(0) == 0) return false;
  }
  if (job->cancel_requested) {
    // Cancelled before the attempt ended: the cancel wins over a retry, or claimNext (which
    // skips cancel_requested) would leave the job queued for ever.
    markCancelled(id, "cancelled by request (" + reason + ")");
  } else if (job->attempts < job->max_attempts) {
    Statement st =
        db_.prepare("UPDATE jobs SET state = 'queued', worker_pid = NULL, error = ? WHERE id = ?");
    st.bind(1, reason).bind(2, id);
    st.run();
    appendEvent(id, "requeued",
                "{\"state\":\"queued\",\"attempt\":" + std::to_string(attempt) +
                    ",\"reason\":" + quoteJson(reason) + "}");
  } else {
    const std::string message = reason + " (attempt " + std::to_string(attempt) + " of " +
                                std::to_string(job->max_attempts) + ", no retries left)";
    Statement st = db_.prepare(std::string("UPDATE jobs SET state = 'failed', worker_pid = NULL, "
                                           "error = ?, finished_at = ") +
                               db_.nowSql() + " WHERE id = ?");
    st.bind(1, message).bind(2, id);
    st.run();
    appendEvent(id, "failed", "{\"state\":\"failed\",\"error\":" + quoteJson(message) + "}");
  }
  tx.commit();
  return true;
}

void JobStore::handBack(std::int64_t id, int attempt, const std::string& reason) {
  WriteTransaction tx(db_);
  const std::optional<JobRecord> job = findLocked(id);
  if (job && job->state == JobState::Running && job->attempts == attempt && job->cancel_requested) {
    markCancelled(id, "cancelled by request (" + reason + ")");
    tx.commit();
    return;
  }
  Statement st = db_.prepare(
      "UPDATE jobs SET state = 'queued', worker_pid = NULL, attempts = attempts - 1 WHERE id = ? "
      "AND state = 'running' AND attempts = ?");
  st.bind(1, id).bind(2, attempt);
  st.run();
  if (db_.changes() == 0) return;
  appendEvent(id, "requeued", "{\"state\":\"queued\",\"reason\":" + quoteJson(reason) + "}");
  tx.commit();
}

int JobStore::recoverInterrupted(const std::string& node) {
  std::vector<std::pair<std::int64_t, int>> running;
  {
    Statement st = db_.prepare(
        "SELECT id, attempts FROM jobs WHERE state = 'running' AND (worker_node = ? OR "
        "worker_node IS NULL)");
    st.bind(1, node);
    while (st.step()) running.emplace_back(st.columnInt(0), static_cast<int>(st.columnInt(1)));
  }
  for (const auto& [id, attempt] : running) {
    requeueOrFail(id, attempt, "the server stopped while the job was running");
  }
  // Rows a build before this fix left queued with the cancel flag set: claimNext never takes
  // them, so they would stay queued for ever.
  std::vector<std::int64_t> stranded;
  {
    Statement st =
        db_.prepare("SELECT id FROM jobs WHERE state = 'queued' AND cancel_requested = 1");
    while (st.step()) stranded.push_back(st.columnInt(0));
  }
  for (const std::int64_t id : stranded) {
    WriteTransaction tx(db_);
    markCancelled(id, "cancelled by request (before the server restarted)");
    tx.commit();
  }
  return static_cast<int>(running.size());
}

std::map<std::string, int> JobStore::countByState() {
  std::map<std::string, int> out;
  for (JobState state : kJobStates) out[std::string(jobStateName(state))] = 0;
  Statement st = db_.prepare("SELECT state, count(*) FROM jobs GROUP BY state");
  while (st.step()) out[st.columnText(0)] = static_cast<int>(st.columnInt(1));
  return out;
}

std::vector<JobEvent> JobStore::eventsAfter(std::int64_t id, std::int64_t after_seq, int limit) {
  Statement st = db_.prepare(
      "SELECT job_id, seq, kind, data, created_at FROM job_events WHERE job_id = ? AND seq > ? "
      "ORDER BY seq LIMIT ?");
  st.bind(1, id).bind(2, after_seq).bind(3, limit);
  std::vector<JobEvent> out;
  while (st.step()) {
    out.push_back(
        {st.columnInt(0), st.columnInt(1), st.columnText(2), st.columnText(3), st.columnText(4)});
  }
  return out;
}

std::vector<double> JobStore::finishedDurations(const std::string& type) {
  Statement st = db_.prepare("SELECT " + db_.secondsBetweenSql("started_at", "finished_at") +
                             " FROM jobs WHERE type = ? AND state IN ('succeeded', 'failed') AND "
                             "started_at IS NOT NULL AND finished_at IS NOT NULL");
  st.bind(1, type);
  std::vector<double> out;
  while (st.step()) out.push_back(st.columnDouble(0));
  return out;
}

std::optional<JobFile> JobStore::file(std::int64_t id, const std::string& name) {
  Statement st = db_.prepare(
      "SELECT name, content_type, content, sha256 FROM job_files WHERE job_id = ? AND name = ?");
  st.bind(1, id).bind(2, name);
  if (!st.step()) return std::nullopt;
  return JobFile{st.columnText(0), st.columnText(1), st.columnText(2), st.columnText(3)};
}

std::optional<JobRecord> JobStore::latestSucceededLto(std::int64_t track_id,
                                                      std::int64_t vehicle_id) {
  Statement st = db_.prepare(
      select("WHERE type = 'lto' AND state = 'succeeded' AND track_id = ? AND vehicle_id = ? "
             "ORDER BY finished_at DESC, id DESC LIMIT 1"));
  st.bind(1, track_id).bind(2, vehicle_id);
  if (!st.step()) return std::nullopt;
  return readJob(st);
}

std::vector<JobStore::LapTimeRow> JobStore::lapTimes(std::optional<std::int64_t> track_id,
                                                     std::optional<std::int64_t> vehicle_id,
                                                     int limit) {
  Statement st = db_.prepare(
      "SELECT j.id, j.type, j.track_id, j.vehicle_id, l.lap, l.lap_time_s, j.finished_at "
      "FROM lap_times l JOIN jobs j ON j.id = l.job_id WHERE j.state = 'succeeded' AND "
      "(?1 IS NULL OR j.track_id = ?1) AND (?2 IS NULL OR j.vehicle_id = ?2) "
      "ORDER BY j.id DESC, l.lap LIMIT ?3");
  st.bind(1, track_id).bind(2, vehicle_id).bind(3, limit);
  std::vector<LapTimeRow> out;
  while (st.step()) {
    out.push_back({st.columnInt(0), st.columnText(1), st.columnInt(2), st.columnInt(3),
                   static_cast<int>(st.columnInt(4)), st.columnDouble(5), st.columnText(6)});
  }
  return out;
}

}  // namespace pitwall::storage
