#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "storage/database.hpp"

namespace pitwall::storage {

struct RegressRun {
  std::int64_t id = 0;
  std::string suite;
  std::string solver_version;
  bool passed = false;
  std::string results;  // JSON array of per-case results
  std::string created_at;
  std::string client;             // the quota key of the client that recorded it
  std::int64_t stored_bytes = 0;  // of results, suite and version
  // Set by list() when the results were left in the database: over its byte budget.
  bool results_omitted = false;
};

struct RegressPage {
  std::vector<RegressRun> runs;
  bool more = false;  // a next page may hold older runs (the page is full or was cut)
};

// The history of `pitwall regress` runs per suite.
class RegressStore {
 public:
  explicit RegressStore(Database& db) : db_(db) {}
  RegressRun insert(const RegressRun& run);
  // Newest first, ids below `before_id`, at most `limit` runs. A page carries at most
  // `max_page_bytes` of results: it ends before the run that would pass that (the caller pages
  // on), and a run whose results alone are larger is listed with results_omitted, so no read
  // holds more than the budget however large old rows are.
  RegressPage listPage(const std::string& suite, std::optional<std::int64_t> before_id, int limit,
                       std::int64_t max_page_bytes);
  std::vector<RegressRun> list(const std::string& suite, int limit) {
    return listPage(suite, std::nullopt, limit, INT64_MAX).runs;
  }

 private:
  Database& db_;
};

}  // namespace pitwall::storage
