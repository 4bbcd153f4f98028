#include "api/job_wakeups.hpp"

namespace pitwall::api {

JobWakeups::Watch::Watch(JobWakeups& owner, std::int64_t job_id) : owner_(owner), job_id_(job_id) {
  std::lock_guard<std::mutex> lock(owner_.mutex_);
  ++owner_.jobs_[job_id].watchers;
}

JobWakeups::Watch::~Watch() {
  std::lock_guard<std::mutex> lock(owner_.mutex_);
  const auto it = owner_.jobs_.find(job_id_);
  if (it != owner_.jobs_.end() && --it->second.watchers == 0) owner_.jobs_.erase(it);
}

std::uint64_t JobWakeups::generationLocked(std::int64_t job_id) const {
  const auto it = jobs_.find(job_id);
  return all_generation_ + (it == jobs_.end() ? 0 : it->second.generation);
}

std::uint64_t JobWakeups::Watch::generation() const {
  std::lock_guard<std::mutex> lock(owner_.mutex_);
  return owner_.generationLocked(job_id_);
}

bool JobWakeups::Watch::wait(std::uint64_t seen, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(owner_.mutex_);
  return owner_.cv_.wait_for(lock, timeout,
                             [&] { return owner_.generationLocked(job_id_) != seen; });
}

void JobWakeups::wake(std::int64_t job_id) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = jobs_.find(job_id);
    if (it == jobs_.end()) return;  // nobody watches it: nothing to wake
    ++it->second.generation;
  }
  cv_.notify_all();
}

void JobWakeups::wakeAll() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++all_generation_;
  }
  cv_.notify_all();
}

void JobWakeups::setLive(bool live) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    live_ = live;
  }
  wakeAll();
}

bool JobWakeups::live() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return live_;
}

}  // namespace pitwall::api
