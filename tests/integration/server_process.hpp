#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pitwall::testing {

// A fresh directory under $TMPDIR (or /tmp), removed with everything in it by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

struct ServerLaunch {
  std::string binary;                                    // the pitwall-server executable
  std::string data_dir;                                  // --data-dir; the database is in it
  std::vector<std::string> args;                         // more flags, e.g. {"--workers", "1"}
  std::vector<std::pair<std::string, std::string>> env;  // set on top of this environment
  std::chrono::seconds start_timeout{60};
  // false for a `--role worker` node: it has no port and is ready once it prints
  // "pitwall-server: worker node NAME running jobs".
  bool http = true;
  // false: no --db of the data dir's SQLite file (the database comes from `args` or PITWALL_DB
  // in `env`).
  bool pass_db = true;
};

// The real pitwall-server as a child process on --port 0 of 127.0.0.1 (RAII: killed with
// SIGKILL and reaped by the destructor unless it has been stopped). stdout and stderr go to
// files in the data dir; the constructor returns once stdout has the "listening on" line and
// throws std::runtime_error (with the server's stderr) when it does not come.
// PITWALL_* variables of this environment are not passed on, so a developer's settings cannot
// change what a test sees.
class ServerProcess {
 public:
  explicit ServerProcess(const ServerLaunch& launch);
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  std::string baseUrl() const;
  std::string dbPath() const { return db_path_; }

  // kill -9 and reap.
  void kill9();
  // SIGTERM, then waits up to `timeout` for the exit; returns the wait status, or nullopt on a
  // timeout (the server is then killed).
  std::optional<int> terminate(std::chrono::seconds timeout);
  bool running() const { return pid_ > 0; }

  std::string stderrText() const;

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  std::string db_path_;
  std::string stdout_path_;
  std::string stderr_path_;
};

// The contents of a file ("" when it cannot be read).
std::string readTextFile(const std::string& path);

// A process's memory from /proc/PID/status, in MiB: resident now (VmRSS) and the most it ever
// was (VmHWM, its high-water mark: the peak of everything it did so far). 0 when unreadable.
struct ProcessMemory {
  double resident_mib = 0;
  double peak_mib = 0;
};
ProcessMemory processMemory(pid_t pid);

// The environment a running process was started with (/proc/PID/environ), NULs as newlines.
std::string processEnvironment(pid_t pid);
// Children of `parent` whose command line contains `marker` (from /proc/*/stat and cmdline).
std::vector<pid_t> childProcesses(pid_t parent, const std::string& marker);

// Waits (polling) until `pid` no longer exists or `timeout` passes; true when it is gone.
bool waitForProcessGone(pid_t pid, std::chrono::seconds timeout);

}  // namespace pitwall::testing
