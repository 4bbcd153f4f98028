#pragma once

#include <algorithm>
#include <chrono>
#include <thread>

#include "storage/database.hpp"

namespace pitwall::storage {

// A failure that goes away by itself: a lock held too long, or a database server that is
// restarting (the connection reopens on the next statement).
inline bool isTransient(const StorageError& e) {
  return e.isBusy() || e.isUnavailable();
}

// Runs `write` and, when it fails transiently (SQLITE_BUSY/LOCKED after the connection's own
// busy timeout, a PostgreSQL lock timeout, an unreachable PostgreSQL), tries again after `pause`,
// doubling up to 2 s, at most `tries` times in all; the last error propagates. For writes a
// transient failure must not turn into a failed job.
template <class Write>
auto retryOnBusy(Write&& write, int tries, std::chrono::milliseconds pause) -> decltype(write()) {
  for (int attempt = 1;; ++attempt) {
    try {
      return write();
    } catch (const StorageError& e) {
      if (!isTransient(e) || attempt >= tries) throw;
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(2 * pause, std::chrono::milliseconds(2000));
  }
}

}  // namespace pitwall::storage
