#include "clients/car/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace pitwall::car {
namespace {

std::string reason() {
  return std::strerror(errno);
}

}  // namespace

RealtimeState enterRealtime(const RealtimeRequest& request) {
  RealtimeState state;
  if (request.cpu >= 0) {
    if (request.cpu >= CPU_SETSIZE) {
      throw std::runtime_error("--cpu " + std::to_string(request.cpu) + ": beyond the " +
                               std::to_string(CPU_SETSIZE) + " CPUs this build can name");
    }
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(request.cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
      throw std::runtime_error("--cpu " + std::to_string(request.cpu) +
                               ": sched_setaffinity: " + reason() +
                               " (name a CPU this machine has and the process may run on; "
                               "`nproc --all`, the cgroup's cpuset)");
    }
    state.cpu = request.cpu;
  }
  if (request.fifo_priority > 0) {
    // Memory first: a real-time process that page-faults in its loop waits milliseconds anyway.
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
      throw std::runtime_error("--realtime " + std::to_string(request.fifo_priority) +
                               ": mlockall: " + reason() +
                               " (run as root, give the binary CAP_IPC_LOCK, or raise "
                               "RLIMIT_MEMLOCK: `ulimit -l unlimited`)");
    }
    state.memory_locked = true;
    sched_param param{};
    param.sched_priority = request.fifo_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
      const std::string why = reason();
      munlockall();
      throw std::runtime_error("--realtime " + std::to_string(request.fifo_priority) +
                               ": sched_setscheduler(SCHED_FIFO): " + why +
                               " (run as root or give the binary CAP_SYS_NICE: `setcap "
                               "cap_sys_nice,cap_ipc_lock+ep mpc-curv`; in a container, also "
                               "the runtime's real-time budget)");
    }
    state.policy = "SCHED_FIFO";
    state.priority = request.fifo_priority;
  }
  return state;
}

}  // namespace pitwall::car
