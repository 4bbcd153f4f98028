#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "api/service_context.hpp"
#include "server/child_process.hpp"

namespace pitwall::server {

struct SupervisorOptions {
  int workers = 2;                // at most this many jobs (processes) at once
  double job_time_limit_s = 900;  // wall clock per attempt; then killed and failed
  double drain_s = 10;            // on shutdown: how long running jobs may finish
  std::chrono::milliseconds poll{100};
  std::string node_name;                   // worker_node of the jobs this node claims
  std::chrono::milliseconds lease{30000};  // renewed every third of it while the job runs
  bool claim = true;                       // false on an API node: it only re-queues lost jobs
  // Memory of one worker process: its RLIMIT_AS, and the resident size past which the
  // supervisor kills it (the job fails, naming the limit: a retry would need the same).
  std::size_t worker_memory_mib = 4096;
};

// Runs queued jobs, each attempt in its own worker process (`<self> --worker ...`), at most
// `workers` at a time. Reaps workers, re-queues the job of a worker that died, kills a worker
// whose job was cancelled or ran out of time, renews the leases of its running jobs and
// re-queues jobs whose lease ran out (their node died). All state lives in the database; this
// object only remembers which process runs which attempt. While the database is unreachable it
// retries with a backoff (0.2 s doubling to 5 s).
class JobSupervisor {
 public:
  JobSupervisor(api::ServiceContext& ctx, SupervisorOptions options, std::string executable);
  ~JobSupervisor();  // stop()
  JobSupervisor(const JobSupervisor&) = delete;
  JobSupervisor& operator=(const JobSupervisor&) = delete;

  void start();
  void wake();
  // Stops claiming, gives running jobs `drain_s` to finish, then kills the rest and hands their
  // jobs back to the queue (without counting the attempt).
  void stop();

 private:
  struct Running {
    std::int64_t job_id;
    int attempt;
    std::chrono::steady_clock::time_point started;
    std::optional<std::chrono::steady_clock::time_point> cancel_seen;
    ChildProcess process;
  };
  static constexpr std::chrono::seconds kCancelGrace{2};
  void loop();
  void tick();
  void reap();
  void enforceCancelAndLimits();
  void fill();
  void renewLeases();
  void sweepExpiredLeases();
  void handBackAll();

  api::ServiceContext& ctx_;
  SupervisorOptions options_;
  std::string executable_;
  std::map<std::int64_t, Running> running_;  // by job id; touched by the loop thread only
  std::chrono::steady_clock::time_point last_renewal_{};
  std::chrono::steady_clock::time_point last_sweep_{};
  std::chrono::milliseconds backoff_{0};  // while the database is unreachable
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stopping_ = false;
  bool woken_ = false;
  std::thread thread_;
};

}  // namespace pitwall::server
