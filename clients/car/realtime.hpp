#pragma once

// Real-time scheduling for the car binary (docs/car.md, "Running it in real time"): on a car the
// controller must not wait behind other processes nor on a page fault. With a priority it takes
// SCHED_FIFO at that priority and locks its memory (mlockall: every page it has and will get
// stays resident); with a CPU it runs on that core only (an isolated one, isolcpus=, is best).

#include <string>

namespace pitwall::car {

struct RealtimeRequest {
  int fifo_priority = 0;  // 1-99; 0: the normal scheduler, memory not locked
  int cpu = -1;           // -1: any core
};

// What the process runs with after enterRealtime (for the ready line).
struct RealtimeState {
  std::string policy = "SCHED_OTHER";
  int priority = 0;
  bool memory_locked = false;
  int cpu = -1;
};

// Applies the request to the calling process. Throws std::runtime_error naming the step that
// failed, the system's reason and what to do (a priority needs root or CAP_SYS_NICE, locked
// memory CAP_IPC_LOCK or a large enough RLIMIT_MEMLOCK, a CPU one the process may use); nothing
// is half applied where it can be undone: a refused priority leaves the normal scheduler.
RealtimeState enterRealtime(const RealtimeRequest& request);

}  // namespace pitwall::car
