#pragma once

#include <algorithm>
#include <chrono>
#include <thread>
#include <utility>

#include "storage/database.hpp"

namespace pitwall::storage {

// A failure that goes away by itself: a lock held too long, or a database server that is
// restarting (the connection reopens on the next statement).
inline bool isTransient(const StorageError& e) {
  return e.isBusy() || e.isUnavailable();
}

// Runs `write`; while it fails with an error that `retryable` accepts and `another_try()` allows
// one more, waits `pause` (doubling up to `max_pause`) and runs it again. Otherwise the error
// propagates.
template <class Write, class Retryable, class AnotherTry>
auto retryWithBackoff(Write&& write, Retryable&& retryable, AnotherTry&& another_try,
                      std::chrono::milliseconds pause, std::chrono::milliseconds max_pause)
    -> decltype(write()) {
  for (;;) {
    try {
      return write();
    } catch (const StorageError& e) {
      if (!retryable(e) || !another_try()) throw;
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(2 * pause, max_pause);
  }
}

// Runs `write` and, when it fails transiently (SQLITE_BUSY/LOCKED after the connection's own
// busy timeout, a PostgreSQL lock timeout, an unreachable PostgreSQL), tries again after `pause`,
// doubling up to 2 s, at most `tries` times in all; the last error propagates. For writes a
// transient failure must not turn into a failed job.
template <class Write>
auto retryOnBusy(Write&& write, int tries, std::chrono::milliseconds pause) -> decltype(write()) {
  int attempt = 1;
  return retryWithBackoff(
      std::forward<Write>(write), isTransient, [&] { return ++attempt <= tries; }, pause,
      std::chrono::milliseconds(2000));
}

// Runs `write` and, while it fails with SQLITE_BUSY/LOCKED, tries again until `deadline`, after
// pauses from 1 ms doubling up to 50 ms: for statements that SQLite's busy handler does not wait
// for.
template <class Write>
auto retryOnBusyUntil(Write&& write, std::chrono::steady_clock::time_point deadline)
    -> decltype(write()) {
  return retryWithBackoff(
      std::forward<Write>(write), [](const StorageError& e) { return e.isBusy(); },
      [&] { return std::chrono::steady_clock::now() < deadline; }, std::chrono::milliseconds(1),
      std::chrono::milliseconds(50));
}

}  // namespace pitwall::storage
