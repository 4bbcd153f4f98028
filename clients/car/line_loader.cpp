#include "clients/car/line_loader.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <utility>

namespace pitwall::car {

LineLoader::LineLoader(Read read)
    : read_(std::move(read)), wake_(eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)) {
  if (!wake_) throw std::runtime_error(std::string("eventfd: ") + std::strerror(errno));
  pthread_attr_t attr;
  int rc = pthread_attr_init(&attr);
  if (rc == 0) {
    rc = pthread_attr_setstacksize(&attr, kLoaderStackBytes);
    if (rc == 0) rc = pthread_create(&worker_, &attr, &LineLoader::entry, this);
    pthread_attr_destroy(&attr);
  }
  if (rc != 0) {
    throw std::runtime_error(std::string("the race-line loader thread: pthread_create: ") +
                             std::strerror(rc));
  }
}

void* LineLoader::entry(void* self) {
  static_cast<LineLoader*>(self)->run();
  return nullptr;
}

LineLoader::~LineLoader() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    queued_.clear();
  }
  work_cv_.notify_all();
  pthread_join(worker_, nullptr);
}

void LineLoader::request(LineRequest r) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queued_.push_back(std::move(r));
  }
  work_cv_.notify_one();
}

void LineLoader::run() {
  // The normal scheduler: at the loop's SCHED_FIFO priority on the loop's core this thread would
  // run to its end before the loop could answer the next state.
  sched_param normal{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    work_cv_.wait(lock, [this] { return stop_ || !queued_.empty(); });
    if (stop_) return;
    LineRequest r = std::move(queued_.front());
    queued_.pop_front();
    running_ = true;
    lock.unlock();
    FinishedLoad out;
    if (r.error.empty()) {
      try {
        out.line = read_(r.path);
      } catch (const std::exception& e) {
        out.error = e.what();
      }
    } else {
      out.error = r.error;
    }
    out.request = std::move(r);
    lock.lock();
    done_.push_back(std::move(out));
    running_ = false;
    signalDone();
    done_cv_.notify_all();
  }
}

void LineLoader::signalDone() {
  // The descriptor is readable exactly while a finished load waits: drained, then raised again if
  // one is left. A write fails only on a full counter, when it is readable anyway.
  std::uint64_t count = 0;
  [[maybe_unused]] const ssize_t n = ::read(wake_.get(), &count, sizeof count);
  if (!done_.empty()) {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t w = ::write(wake_.get(), &one, sizeof one);
  }
}

FinishedLoad LineLoader::popDone() {
  FinishedLoad out = std::move(done_.front());
  done_.pop_front();
  signalDone();
  return out;
}

std::optional<FinishedLoad> LineLoader::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (done_.empty()) {
    signalDone();
    return std::nullopt;
  }
  return popDone();
}

FinishedLoad LineLoader::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  done_cv_.wait(lock, [this] { return !done_.empty(); });
  return popDone();
}

bool LineLoader::pending() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return running_ || !queued_.empty() || !done_.empty();
}

}  // namespace pitwall::car
