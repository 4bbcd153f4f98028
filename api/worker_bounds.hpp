#pragma once

#include <cstddef>
#include <string>

#include "solver/lto/lto_scheme.hpp"

namespace pitwall::api {

// What a job may ask of a worker process: one attempt's wall-clock limit (--job-time-limit) and
// the memory a worker may use (--worker-memory-mb, its RLIMIT_AS and watchdog).
struct WorkerBounds {
  double job_time_limit_s = 900;
  std::size_t memory_mib = 4096;
};
// What a worker holds besides the LTO's grid: the binary, its libraries, the track (a 100 000
// point centre line is the largest) and the result files.
inline constexpr std::size_t kWorkerBaseMib = 256;
// The most intervals an LTO of `scheme` may have in such a worker, refined grids included
// (never more than the solver's own cap of 40 000).
int maxLtoIntervals(const WorkerBounds& bounds, LtoScheme scheme);
// Why a grid of `intervals` does not fit such a worker: what it needs, what the worker has and
// the largest grid that fits.
std::string gridTooLargeText(int intervals, LtoScheme scheme, const WorkerBounds& bounds);

}  // namespace pitwall::api
