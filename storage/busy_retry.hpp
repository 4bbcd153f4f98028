#pragma once

#include <chrono>
#include <thread>

#include "storage/database.hpp"

namespace pitwall::storage {

// Runs `write` and, when it fails with SQLITE_BUSY/LOCKED (after the connection's own busy
// timeout), tries again after `pause`, at most `tries` times in all; the last error propagates.
// For writes a transient lock must not turn into a failed job.
template <class Write>
auto retryOnBusy(Write&& write, int tries, std::chrono::milliseconds pause) -> decltype(write()) {
  for (int attempt = 1;; ++attempt) {
    try {
      return write();
    } catch (const StorageError& e) {
      if (!e.isBusy() || attempt >= tries) throw;
    }
    std::this_thread::sleep_for(pause);
  }
}

}  // namespace pitwall::storage
