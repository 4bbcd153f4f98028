#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "storage/database.hpp"

namespace pitwall::storage {

// One solved (or failed) point of a sweep: what its part's worker stored.
struct SweepPointRecord {
  std::int64_t sweep_job_id = 0;
  int point = 0;  // the index in the sweep's grid (axis 0 major)
  std::int64_t part_job_id = 0;
  std::string state;  // "solved" | "failed"
  std::optional<double> lap_time_s;
  std::string summary;  // JSON: values, lap time, solve figures, sensitivities, error
};

// The points of sweep jobs. A point is written by the worker of its part, each in one write
// transaction that also moves the sweep's progress and appends a "point" event to the sweep's
// stream, so a client watching the sweep sees every point as it is solved.
class SweepPointStore {
 public:
  explicit SweepPointStore(Database& db) : db_(db) {}

  // Stores the point (replacing one an earlier attempt stored) while the part's attempt is
  // running; false (nothing written) when it is not: the part was requeued or cancelled.
  // `total` is the sweep's number of points, for its progress.
  bool store(const SweepPointRecord& point, int part_attempt, const std::string& race_line,
             int total);
  // Every point stored so far, by point index; without the race lines.
  std::vector<SweepPointRecord> list(std::int64_t sweep_job_id);
  std::optional<SweepPointRecord> find(std::int64_t sweep_job_id, int point);
  std::optional<std::string> raceLine(std::int64_t sweep_job_id, int point);

 private:
  Database& db_;
};

}  // namespace pitwall::storage
