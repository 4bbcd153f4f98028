#pragma once

#include <cstdint>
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
};

// The history of `pitwall regress` runs per suite.
class RegressStore {
 public:
  explicit RegressStore(Database& db) : db_(db) {}
  RegressRun insert(const RegressRun& run);
  // Newest first.
  std::vector<RegressRun> list(const std::string& suite, int limit);

 private:
  Database& db_;
};

}  // namespace pitwall::storage
