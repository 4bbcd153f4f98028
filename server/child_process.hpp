#pragma once

#include <sys/resource.h>
#include <sys/types.h>
#include <optional>
#include <string>
#include <vector>

namespace pitwall::server {

// What the child gets besides its arguments: descriptors for its stdin/stdout (dup2'd in the
// child; -1 keeps the server's), resource limits, set between fork and exec so that they hold
// from the child's first instruction (RLIMIT_AS then counts the new program's address space
// alone: exec replaces the server's), and its environment.
struct ChildSetup {
  int stdin_fd = -1;
  int stdout_fd = -1;
  std::optional<rlim_t> address_space_bytes;  // RLIMIT_AS
  std::optional<rlim_t> cpu_seconds;          // RLIMIT_CPU: SIGXCPU at this, SIGKILL 1 s later
  // The child's whole environment ("NAME=value" each); nullopt: the server's own.
  std::optional<std::vector<std::string>> environment;
};

// A child process (RAII): started with fork + execve, killed and reaped in the destructor so a
// worker never outlives the object that owns it. The child also gets PR_SET_PDEATHSIG(SIGKILL):
// when the server dies (even by kill -9) its workers die with it instead of writing results
// for jobs that the restarted server has re-queued.
//
// The constructor returns once the child has exec'd (a close-on-exec pipe tells), so from then
// on everything /proc says of it is the new program's own: between fork and exec the child
// shares the server's pages, and its resident size is the server's (a parser's memory budget
// was charged with 1.3 GB of a large server's memory that way).
class ChildProcess {
 public:
  // Throws std::system_error when fork or exec fails (errno of the failure); a failure of the
  // set-up between them shows as exit code 126.
  ChildProcess(const std::string& executable, const std::vector<std::string>& args,
               const ChildSetup& setup = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;

  pid_t pid() const { return pid_; }
  // Non-blocking: the wait status once the child has exited, nullopt while it runs.
  std::optional<int> poll();
  // Blocks until the child has exited; returns the wait status.
  int wait();
  void signal(int sig);
  bool running() const { return pid_ > 0 && !status_; }

  // "exit code 1", "killed by signal 9 (Killed)".
  static std::string describe(int wait_status);

 private:
  void killAndReap();
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// The path of the running executable (/proc/self/exe), to start workers from the same binary.
std::string selfExecutable();

}  // namespace pitwall::server
