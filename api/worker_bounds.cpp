#include "api/worker_bounds.hpp"

#include <algorithm>

#include "solver/lto/lto_memory.hpp"
#include "solver/lto/lto_options.hpp"

namespace pitwall::api {

int maxLtoIntervals(const WorkerBounds& bounds, LtoScheme scheme) {
  const std::size_t lto_mib =
      bounds.memory_mib > kWorkerBaseMib ? bounds.memory_mib - kWorkerBaseMib : 0;
  return std::min(LtoOptions{}.max_intervals, ltoIntervalsWithin(lto_mib << 20, scheme));
}

std::string gridTooLargeText(int intervals, LtoScheme scheme, const WorkerBounds& bounds) {
  return "a grid of " + std::to_string(intervals) + " intervals needs about " +
         std::to_string((ltoMemoryBytes(intervals, scheme) >> 20) + kWorkerBaseMib) +
         " MiB, more than a worker's " + std::to_string(bounds.memory_mib) +
         " MiB (the server's --worker-memory-mb); at most " +
         std::to_string(maxLtoIntervals(bounds, scheme) - 1) + " nodes with this scheme";
}

}  // namespace pitwall::api
