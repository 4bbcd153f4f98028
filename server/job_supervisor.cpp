#include "server/job_supervisor.hpp"

#include <algorithm>
#include <csignal>
#include <iostream>

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "server/child_environment.hpp"
#include "server/file_descriptor.hpp"
#include "server/job_worker.hpp"
#include "server/process_memory.hpp"
#include "storage/job_store.hpp"
#include "storage/open_database.hpp"

namespace pitwall::server {

JobSupervisor::JobSupervisor(api::ServiceContext& ctx, SupervisorOptions options,
                             std::string executable)
    : ctx_(ctx), options_(options), executable_(std::move(executable)) {
  ctx_.setWorkerCount(options_.workers);
}

JobSupervisor::~JobSupervisor() {
  stop();
}

void JobSupervisor::start() {
  const int recovered = storage::JobStore(ctx_.db()).recoverInterrupted(options_.node_name);
  if (recovered > 0) {
    std::cerr << "pitwall-server: " << recovered
              << " job(s) were running when the server last stopped: re-queued or failed\n";
  }
  thread_ = std::thread([this] { loop(); });
}

void JobSupervisor::wake() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    woken_ = true;
  }
  cv_.notify_one();
}

void JobSupervisor::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void JobSupervisor::loop() {
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait_for(lock, std::max(options_.poll, backoff_), [this] { return stopping_ || woken_; });
      woken_ = false;
      if (stopping_) break;
    }
    try {
      tick();
      backoff_ = std::chrono::milliseconds(0);
    } catch (const storage::StorageError& e) {
      if (!e.isUnavailable()) {
        std::cerr << "pitwall-server: supervisor: " << e.what() << "\n";
        continue;
      }
      // Reconnects on the next statement; not every 100 ms against a server that is down.
      backoff_ = std::min(std::max(2 * backoff_, std::chrono::milliseconds(200)),
                          std::chrono::milliseconds(5000));
      std::cerr << "pitwall-server: supervisor: database unreachable, next try in "
                << backoff_.count() << " ms: " << e.what() << "\n";
    } catch (const std::exception& e) {
      // A busy database or a failed fork must not end the supervisor: try again next tick.
      std::cerr << "pitwall-server: supervisor: " << e.what() << "\n";
    }
  }
  // Drain: let running jobs finish for a while, then hand the rest back.
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int>(options_.drain_s * 1000));
  while (!running_.empty() && std::chrono::steady_clock::now() < deadline) {
    try {
      reap();
      enforceCancelAndLimits();
    } catch (const std::exception& e) {
      std::cerr << "pitwall-server: supervisor: " << e.what() << "\n";
    }
    std::this_thread::sleep_for(options_.poll);
  }
  handBackAll();
}

void JobSupervisor::tick() {
  reap();
  enforceCancelAndLimits();
  renewLeases();
  sweepExpiredLeases();
  if (options_.claim) fill();
}

void JobSupervisor::renewLeases() {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_renewal_ < options_.lease / 3) return;
  storage::JobStore jobs(ctx_.db());
  for (auto it = running_.begin(); it != running_.end();) {
    if (jobs.renewLease(it->first, it->second.attempt, options_.lease)) {
      ++it;
      continue;
    }
    // Another node re-queued the attempt (our lease ran out while we could not reach the
    // database): the attempt guard already refuses this worker's writes; stop it.
    std::cerr << "pitwall-server: job " << it->first << " attempt " << it->second.attempt
              << " was taken from this node (lease ran out); stopping its worker\n";
    it->second.process.signal(SIGKILL);
    it->second.process.wait();
    it = running_.erase(it);
    ctx_.runningWorkers() = static_cast<int>(running_.size());
  }
  last_renewal_ = now;
}

void JobSupervisor::sweepExpiredLeases() {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_sweep_ < std::chrono::seconds(1)) return;
  last_sweep_ = now;
  const int requeued = storage::JobStore(ctx_.db()).requeueExpiredLeases();
  if (requeued > 0) {
    std::cerr << "pitwall-server: " << requeued
              << " job(s) whose worker node stopped renewing the lease: re-queued or failed\n";
  }
}

void JobSupervisor::reap() {
  storage::JobStore jobs(ctx_.db());
  for (auto it = running_.begin(); it != running_.end();) {
    const std::optional<int> status = it->second.process.poll();
    if (!status) {
      ++it;
      continue;
    }
    const bool clean = WIFEXITED(*status) && (WEXITSTATUS(*status) == kWorkerDone ||
                                              WEXITSTATUS(*status) == kWorkerStale);
    if (!clean) {
      // Died without storing an outcome (crash, OOM kill, kill -9): a new attempt, while left.
      jobs.requeueOrFail(it->second.job_id, it->second.attempt,
                         "worker process " + ChildProcess::describe(*status));
    }
    it = running_.erase(it);
    ctx_.runningWorkers() = static_cast<int>(running_.size());
  }
}

void JobSupervisor::enforceCancelAndLimits() {
  storage::JobStore jobs(ctx_.db());
  const auto now = std::chrono::steady_clock::now();
  for (auto it = running_.begin(); it != running_.end();) {
    Running& r = it->second;
    const auto job = jobs.find(r.job_id);
    if (job && job->cancel_requested && !r.cancel_seen) r.cancel_seen = now;
    // A cancelled worker gets a grace period to stop at its next iteration and store
    // "cancelled" itself; one that does not (stuck in a factorisation) is killed.
    const bool cancel_overdue = r.cancel_seen && now - *r.cancel_seen > kCancelGrace;
    const bool time_overdue =
        std::chrono::duration<double>(now - r.started).count() > options_.job_time_limit_s;
    // The watchdog beside RLIMIT_AS (and the only memory fence of the sanitizer builds).
    const bool memory_overdue = residentBytes(r.process.pid()) > (options_.worker_memory_mib << 20);
    if (!cancel_overdue && !time_overdue && !memory_overdue) {
      ++it;
      continue;
    }
    r.process.signal(SIGKILL);
    r.process.wait();
    storage::JobOutcome outcome;
    if (cancel_overdue) {
      outcome.state = storage::JobState::Cancelled;
      outcome.error = "cancelled by request";
    } else if (time_overdue) {
      outcome.state = storage::JobState::Failed;
      outcome.error = "time limit of " + std::to_string(options_.job_time_limit_s) +
                      " s exceeded; the worker was stopped";
    } else {
      outcome.state = storage::JobState::Failed;
      outcome.error = "the worker needed more than " + std::to_string(options_.worker_memory_mib) +
                      " MiB of memory (the server's --worker-memory-mb) and was stopped";
    }
    outcome.final_event_data =
        nlohmann::json{{"state", outcome.state}, {"error", *outcome.error}}.dump();
    jobs.finish(r.job_id, r.attempt, outcome);
    it = running_.erase(it);
    ctx_.runningWorkers() = static_cast<int>(running_.size());
  }
}

void JobSupervisor::fill() {
  storage::JobStore jobs(ctx_.db());
  while (static_cast<int>(running_.size()) < options_.workers) {
    std::optional<storage::JobRecord> job = jobs.claimNext(options_.node_name, options_.lease);
    if (!job) break;
    const std::vector<std::string> args = {
        "--worker-job",       std::to_string(job->id),
        "--worker-attempt",   std::to_string(job->attempts),
        "--worker-memory-mb", std::to_string(options_.worker_memory_mib),
        "--db-on-stdin"};
    try {
      // The database (a PostgreSQL URL may hold a password) goes on the worker's stdin: a
      // command line is shown to every user of the machine (ps), an environment to the
      // owner's processes (/proc/PID/environ).
      Pipe db_pipe = Pipe::open();
      const std::string db_line = ctx_.dbPath() + "\n";
      if (::write(db_pipe.write.get(), db_line.data(), db_line.size()) !=
          static_cast<ssize_t>(db_line.size())) {
        throw std::runtime_error("cannot pass the database to the worker");
      }
      db_pipe.write.reset();
      ChildSetup setup;
      setup.stdin_fd = db_pipe.read.get();
      setup.environment = workerEnvironment();
      if (addressSpaceLimitWorks()) setup.address_space_bytes = options_.worker_memory_mib << 20;
      ChildProcess process(executable_, args, setup);
      jobs.setWorkerPid(job->id, process.pid());
      running_.emplace(job->id, Running{job->id, job->attempts, std::chrono::steady_clock::now(),
                                        std::nullopt, std::move(process)});
    } catch (const std::exception& e) {
      jobs.requeueOrFail(job->id, job->attempts, std::string("cannot start a worker: ") + e.what());
      throw;
    }
    ctx_.runningWorkers() = static_cast<int>(running_.size());
  }
}

void JobSupervisor::handBackAll() {
  storage::JobStore jobs(ctx_.db());
  for (auto& [id, r] : running_) {
    r.process.signal(SIGKILL);
    r.process.wait();
    jobs.handBack(id, r.attempt, "the server shut down before the job finished");
  }
  running_.clear();
  ctx_.runningWorkers() = 0;
}

}  // namespace pitwall::server
