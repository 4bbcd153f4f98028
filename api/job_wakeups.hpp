#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>

namespace pitwall::api {

// Where event streams wait for their job's next event: keyed by job id, with a generation
// counter per job (and one for all), so a wake-up that comes between a stream's read of the
// events table and its wait is not lost. Whoever learns that a job has new events (the
// PostgreSQL listener) calls wake(); a stream without a wake-up still re-reads at its timeout.
class JobWakeups {
 public:
  // A stream's registration (RAII): only jobs someone watches are tracked.
  class Watch {
   public:
    Watch(JobWakeups& owner, std::int64_t job_id);
    ~Watch();
    Watch(const Watch&) = delete;
    Watch& operator=(const Watch&) = delete;

    // Read before the table: wait() returns at once if anything woke the job since.
    std::uint64_t generation() const;
    // Until the job's generation differs from `seen`, or the timeout. True when woken.
    bool wait(std::uint64_t seen, std::chrono::milliseconds timeout) const;

   private:
    JobWakeups& owner_;
    std::int64_t job_id_;
  };

  void wake(std::int64_t job_id);
  // Every watched job: after the notification channel was down, anything may have been missed;
  // and when it goes down, so that streams switch to polling at once.
  void wakeAll();

  // Whether wake-ups arrive at all (PostgreSQL's listener connected): streams then wait long,
  // otherwise they poll.
  void setLive(bool live);
  bool live() const;

 private:
  struct Entry {
    int watchers = 0;
    std::uint64_t generation = 0;
  };
  std::uint64_t generationLocked(std::int64_t job_id) const;

  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::map<std::int64_t, Entry> jobs_;
  std::uint64_t all_generation_ = 0;
  bool live_ = false;
};

}  // namespace pitwall::api
