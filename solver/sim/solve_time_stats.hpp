#pragma once

#include <vector>

namespace pitwall {

struct SolveTimeStats {
  double median_ms = 0.0;
  double p99_ms =
      0.0;  // nearest rank: the smallest value with >= 99% of the samples at or below it
  double max_ms = 0.0;
};

// Median, nearest-rank p99 and max of per-step solve times [ms]; all zero for no samples. Shared by
// the simulator's summary, the car binary's deadline statistics and the benchmarks, so the three
// report the same statistic.
SolveTimeStats summarizeSolveTimes(std::vector<double> ms);

}  // namespace pitwall
