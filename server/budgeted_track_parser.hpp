#pragma once

#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <string>

#include "api/track_summary.hpp"

namespace pitwall::server {

// What one upload may cost to parse and smooth (--parse-time-limit, --parse-memory-mb) and how
// many uploads are parsed at once (--parse-processes): at most processes × memory in all.
struct TrackParseBudget {
  double time_limit_s = 20;
  std::size_t memory_mib = 1024;
  int processes = 2;
};

// Parses and smooths uploads off the HTTP threads: each in its own child process
// (pitwall-server --parse-track) under RLIMIT_AS and RLIMIT_CPU, killed by the server at the
// wall-clock limit or when its resident memory passes the budget (which also holds where
// RLIMIT_AS cannot be used: the sanitizer builds reserve terabytes of shadow memory). A parser
// that runs out of its budget is a 422 that names the limit; the server never holds more
// than `processes` of them.
class BudgetedTrackParser {
 public:
  BudgetedTrackParser(std::string executable, TrackParseBudget budget);

  // Throws api::ApiError: the parser's own rejection (422 track_rejected), 422
  // parse_budget_exceeded, 503 parser_busy when no process slot frees up within the time
  // limit, 500 when the parser process itself failed.
  api::TrackSummary operator()(const std::string& content, const std::string& filename);

 private:
  class Slot;
  api::TrackSummary runParser(const std::string& content, const std::string& filename);

  std::string executable_;
  TrackParseBudget budget_;
  std::mutex mutex_;
  std::condition_variable slot_freed_;
  int running_ = 0;
};

}  // namespace pitwall::server
