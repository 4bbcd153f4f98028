#pragma once

// Loads race lines beside the control loop (docs/car.md, "Loading a new race line"): reading a
// line file and building its path and controller takes 16-28 ms on FSG, most of a 25 ms period,
// so it runs on a thread of its own while the loop goes on answering states on the line in use.
// The loop takes each finished load between two periods (take()) and installs it there. Requests
// are answered in the order they came, a refused one (a bad path field) included: each waits for
// the ones before it. One worker thread, started with the loader, at the normal scheduler's
// priority: under `--realtime` it must not hold up the loop, which it would at the loop's own FIFO
// priority on the loop's core. Its stack is kLoaderStackBytes, not the default 8 MiB: under
// `--realtime` every page of it is locked in memory.

#include <pthread.h>

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "clients/car/line_reader.hpp"
#include "clients/car/race_line_controller.hpp"

namespace pitwall::car {

// What asked for a race line: a load_line line (answered with its seq, in input order), or a
// SIGHUP (after the command of `after_seq`: no input line is answered).
struct LineRequestOrigin {
  long long seq = 0;
  bool signal = false;
};

struct LineRequest {
  std::string path;
  LineRequestOrigin origin;
  std::string error;  // refused before any reading (the request's own fault): nothing is read
};

struct FinishedLoad {
  LineRequest request;
  std::unique_ptr<RaceLineController::LoadedLine> line;  // null: refused, `error` says why
  std::string error;
};

// The loader thread's stack. Every line load of the car.* and outside.* tests (load_line, SIGHUP,
// --load-by-signal) ran with this at 256 KiB; this is eight times that.
inline constexpr std::size_t kLoaderStackBytes = std::size_t{2} << 20;

class LineLoader {
 public:
  using Read = std::function<std::unique_ptr<RaceLineController::LoadedLine>(const std::string&)>;

  // `read` runs on the worker thread (RaceLineController::read). Throws std::runtime_error when
  // the wake-up descriptor or the thread cannot be made.
  explicit LineLoader(Read read);
  ~LineLoader();  // drops the queued requests, waits for a load in progress
  LineLoader(const LineLoader&) = delete;
  LineLoader& operator=(const LineLoader&) = delete;

  // Queues a request; the worker starts on it when the ones before it are done.
  void request(LineRequest r);
  // The oldest request, if it is done (never blocks). Drains the wake-up descriptor.
  std::optional<FinishedLoad> take();
  // The oldest request, waiting for it. Precondition: pending().
  FinishedLoad wait();
  bool pending() const;
  // Readable while a finished load waits to be taken (waitForInputOrWake).
  int wakeFd() const { return wake_.get(); }

 private:
  static void* entry(void* self);
  void run();  // the worker thread
  // With mutex_ held: the wake-up descriptor readable exactly while done_ holds a load.
  void signalDone();
  // With mutex_ held and done_ not empty: the oldest finished load.
  FinishedLoad popDone();

  Read read_;
  UniqueFd wake_;
  mutable std::mutex mutex_;
  std::condition_variable work_cv_;  // a request queued, or stop_
  std::condition_variable done_cv_;  // a load finished
  std::deque<LineRequest> queued_;   // not yet started
  std::deque<FinishedLoad> done_;    // finished, not yet taken
  bool running_ = false;
  bool stop_ = false;
  pthread_t worker_{};  // started last in the constructor, when every member is ready
};

}  // namespace pitwall::car
