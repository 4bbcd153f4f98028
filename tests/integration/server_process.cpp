#include "tests/integration/server_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

extern char** environ;

namespace pitwall::testing {

namespace {

using Clock = std::chrono::steady_clock;

std::string tempRoot() {
  const char* t = std::getenv("TMPDIR");
  return t && *t ? t : "/tmp";
}

// Tells which start of a server in the same data dir a log file belongs to.
int nextLaunchNumber(const std::string& dir) {
  int n = 1;
  while (std::filesystem::exists(dir + "/server-" + std::to_string(n) + ".stdout")) ++n;
  return n;
}

// The environment of the child: ours without PITWALL_*, plus `extra`.
std::vector<std::string> childEnvironment(
    const std::vector<std::pair<std::string, std::string>>& extra) {
  std::vector<std::string> out;
  for (char** e = environ; *e; ++e) {
    if (std::strncmp(*e, "PITWALL_", 8) != 0) out.emplace_back(*e);
  }
  for (const auto& [k, v] : extra) out.push_back(k + "=" + v);
  return out;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (std::string& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

// RAII for posix_spawn_file_actions_t.
class FileActions {
 public:
  FileActions() { posix_spawn_file_actions_init(&actions_); }
  ~FileActions() { posix_spawn_file_actions_destroy(&actions_); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
  void open(int fd, const std::string& path) {
    posix_spawn_file_actions_addopen(&actions_, fd, path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
  }
  void devNull(int fd) {
    posix_spawn_file_actions_addopen(&actions_, fd, "/dev/null", O_RDONLY, 0);
  }
  const posix_spawn_file_actions_t* get() const { return &actions_; }

 private:
  posix_spawn_file_actions_t actions_;
};

// The port of "pitwall-server: listening on http://HOST:PORT (...)" once that line is complete.
std::optional<int> listeningPort(const std::string& out) {
  const std::string marker = "listening on http://";
  const std::size_t at = out.find(marker);
  if (at == std::string::npos) return std::nullopt;
  const std::size_t end = out.find(' ', at + marker.size());
  const std::size_t colon = out.rfind(':', end);
  if (end == std::string::npos || colon == std::string::npos || colon < at) return std::nullopt;
  const std::string digits = out.substr(colon + 1, end - colon - 1);
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) {
    return std::nullopt;
  }
  return std::stoi(digits);
}

}  // namespace

TempDir::TempDir() {
  std::string pattern = tempRoot() + "/pitwall-it-XXXXXX";
  if (!mkdtemp(pattern.data())) {
    throw std::system_error(errno, std::generic_category(), "mkdtemp " + pattern);
  }
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

ServerProcess::ServerProcess(const ServerLaunch& launch) {
  const int n = nextLaunchNumber(launch.data_dir);
  stdout_path_ = launch.data_dir + "/server-" + std::to_string(n) + ".stdout";
  stderr_path_ = launch.data_dir + "/server-" + std::to_string(n) + ".stderr";
  db_path_ = launch.data_dir + "/pitwall.sqlite3";

  std::vector<std::string> argv = {launch.binary, "--host",     "127.0.0.1",    "--port",
                                   "0",           "--data-dir", launch.data_dir};
  if (launch.pass_db) {
    argv.push_back("--db");
    argv.push_back(db_path_);
  }
  argv.insert(argv.end(), launch.args.begin(), launch.args.end());
  std::vector<std::string> envp = childEnvironment(launch.env);
  std::vector<char*> argv_p = pointers(argv);
  std::vector<char*> envp_p = pointers(envp);

  FileActions actions;
  actions.devNull(0);
  actions.open(1, stdout_path_);
  actions.open(2, stderr_path_);
  const int rc = posix_spawn(&pid_, launch.binary.c_str(), actions.get(), nullptr, argv_p.data(),
                             envp_p.data());
  if (rc != 0) {
    pid_ = -1;
    throw std::system_error(rc, std::generic_category(), "posix_spawn " + launch.binary);
  }

  const auto deadline = Clock::now() + launch.start_timeout;
  while (Clock::now() < deadline) {
    const std::string out = readTextFile(stdout_path_);
    if (!launch.http && out.find("pitwall-server: worker node ") != std::string::npos) return;
    if (const std::optional<int> port = listeningPort(out)) {
      port_ = *port;
      return;
    }
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      throw std::runtime_error("pitwall-server exited during start-up (status " +
                               std::to_string(status) + "): " + stderrText());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill9();
  throw std::runtime_error("pitwall-server did not print its port in time: " + stderrText());
}

ServerProcess::~ServerProcess() {
  if (running()) kill9();
}

std::string ServerProcess::baseUrl() const {
  return "http://127.0.0.1:" + std::to_string(port_);
}

void ServerProcess::kill9() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
}

std::optional<int> ServerProcess::terminate(std::chrono::seconds timeout) {
  if (pid_ <= 0) return std::nullopt;
  ::kill(pid_, SIGTERM);
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return status;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill9();
  return std::nullopt;
}

std::string ServerProcess::stderrText() const {
  return readTextFile(stderr_path_);
}

std::string readTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

ProcessMemory processMemory(pid_t pid) {
  ProcessMemory m;
  std::istringstream status(readTextFile("/proc/" + std::to_string(pid) + "/status"));
  std::string line;
  while (std::getline(status, line)) {
    std::istringstream fields(line);
    std::string name;
    double kib = 0;
    fields >> name >> kib;
    if (name == "VmRSS:") m.resident_mib = kib / 1024;
    if (name == "VmHWM:") m.peak_mib = kib / 1024;
  }
  return m;
}

std::string processEnvironment(pid_t pid) {
  std::string env = readTextFile("/proc/" + std::to_string(pid) + "/environ");
  for (char& c : env) {
    if (c == '\0') c = '\n';
  }
  return env;
}

std::vector<pid_t> childProcesses(pid_t parent, const std::string& marker) {
  std::vector<pid_t> out;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = readTextFile(entry.path().string() + "/stat");
    const std::size_t paren = stat.rfind(')');
    if (paren == std::string::npos) continue;
    std::istringstream rest(stat.substr(paren + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid != parent) continue;
    std::string cmdline = readTextFile(entry.path().string() + "/cmdline");
    for (char& c : cmdline) {
      if (c == '\0') c = ' ';
    }
    if (cmdline.find(marker) != std::string::npos) out.push_back(std::stoi(name));
  }
  return out;
}

bool waitForProcessGone(pid_t pid, std::chrono::seconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (::kill(pid, 0) != 0 && errno == ESRCH) return true;
    // A zombie nobody has reaped yet (PID 1 of a container may not reap) is gone too.
    const std::string stat = readTextFile("/proc/" + std::to_string(pid) + "/stat");
    const std::size_t paren = stat.rfind(')');
    if (paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] == 'Z')
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

}  // namespace pitwall::testing
