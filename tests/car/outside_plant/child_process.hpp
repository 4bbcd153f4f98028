#pragma once

// The controller under test as a child process on two pipes, as a car runs it: one line to its
// stdin, one line back from its stdout. Its stderr goes to a file. RAII: the destructor closes
// the pipes (the child sees the end of its input), waits for it and kills it if it hangs.

#include <string>
#include <vector>

namespace outside {

class ChildProcess {
 public:
  // argv[0] is the program; stderr_path receives its stderr.
  ChildProcess(const std::vector<std::string>& argv, const std::string& stderr_path);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  void writeLine(const std::string& line);
  // The next line (without '\n'); throws after timeout_s without one, or at the end of output.
  std::string readLine(double timeout_s);
  // Closes its stdin and waits for it to exit; returns the exit status (128 + signal if killed).
  int finish(double timeout_s);
  // kill(2) on the child, e.g. SIGHUP to make it read its race line again.
  void sendSignal(int sig);

 private:
  int pid_ = -1;
  int to_child_ = -1;
  int from_child_ = -1;
  std::string buffer_;
};

}  // namespace outside
