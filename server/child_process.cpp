#include "server/child_process.hpp"

#include <csignal>
#include <cstring>
#include <system_error>
#include <utility>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace pitwall::server {

ChildProcess::ChildProcess(const std::string& executable, const std::vector<std::string>& args,
                           const ChildSetup& setup) {
  // Everything the child needs is built before fork: between fork and exec a multi-threaded
  // parent's child may only make async-signal-safe calls.
  std::vector<std::string> storage;
  storage.reserve(args.size() + 1);
  storage.push_back(executable);
  for (const std::string& a : args) storage.push_back(a);
  std::vector<char*> argv;
  for (std::string& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_storage;
  std::vector<char*> envp;
  if (setup.environment) {
    env_storage = *setup.environment;
    for (std::string& s : env_storage) envp.push_back(s.data());
    envp.push_back(nullptr);
  }
  char** const child_env = setup.environment ? envp.data() : environ;
  const pid_t parent = getpid();
  // Closed by a successful exec (O_CLOEXEC); carries errno when exec fails.
  int exec_pipe[2];
  if (pipe2(exec_pipe, O_CLOEXEC) != 0)
    throw std::system_error(errno, std::generic_category(), "pipe");
  const int exec_read = exec_pipe[0];
  const int exec_write = exec_pipe[1];

  const pid_t pid = fork();
  if (pid < 0) {
    const int error = errno;
    close(exec_read);
    close(exec_write);
    throw std::system_error(error, std::generic_category(), "fork");
  }
  if (pid == 0) {
    // The server blocks SIGTERM/SIGINT in every thread to sigwait for them; the mask survives
    // exec, so give the worker the default one back.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(126);  // the parent died before prctl took effect
    if (setup.stdin_fd >= 0 && dup2(setup.stdin_fd, STDIN_FILENO) < 0) _exit(126);
    if (setup.stdout_fd >= 0 && dup2(setup.stdout_fd, STDOUT_FILENO) < 0) _exit(126);
    if (setup.address_space_bytes) {
      const rlimit as{*setup.address_space_bytes, *setup.address_space_bytes};
      if (setrlimit(RLIMIT_AS, &as) != 0) _exit(126);
    }
    if (setup.cpu_seconds) {
      const rlimit cpu{*setup.cpu_seconds, *setup.cpu_seconds + 1};
      if (setrlimit(RLIMIT_CPU, &cpu) != 0) _exit(126);
      // SIGXCPU dumps core by default: a child stopped by its budget leaves no core file.
      const rlimit no_core{0, 0};
      setrlimit(RLIMIT_CORE, &no_core);
    }
    // cpp-httplib 0.11.4 accepts client sockets without SOCK_CLOEXEC: a worker would hold
    // them open (a client's connection outliving the server's close of it). Keep 0-2, and the
    // exec pipe until exec closes it.
    close(exec_read);
    if (exec_write > 3) close_range(3, static_cast<unsigned>(exec_write) - 1, 0);
    close_range(static_cast<unsigned>(exec_write) + 1, ~0U, 0);
    execve(argv[0], argv.data(), child_env);
    const int error = errno;
    (void)!write(exec_write, &error, sizeof error);
    _exit(127);
  }
  close(exec_write);
  int exec_error = 0;
  ssize_t n = 0;
  do {
    n = read(exec_read, &exec_error, sizeof exec_error);
  } while (n < 0 && errno == EINTR);
  close(exec_read);
  pid_ = pid;
  if (n == static_cast<ssize_t>(sizeof exec_error)) {
    wait();
    pid_ = -1;
    throw std::system_error(exec_error, std::generic_category(), "exec " + executable);
  }
}

ChildProcess::~ChildProcess() {
  killAndReap();
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : pid_(std::exchange(other.pid_, -1)), status_(std::exchange(other.status_, std::nullopt)) {}

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    killAndReap();
    pid_ = std::exchange(other.pid_, -1);
    status_ = std::exchange(other.status_, std::nullopt);
  }
  return *this;
}

std::optional<int> ChildProcess::poll() {
  if (status_ || pid_ <= 0) return status_;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) status_ = status;
  return status_;
}

int ChildProcess::wait() {
  if (status_ || pid_ <= 0) return status_.value_or(0);
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  status_ = status;
  return status;
}

void ChildProcess::signal(int sig) {
  if (running()) kill(pid_, sig);
}

void ChildProcess::killAndReap() {
  if (running()) {
    kill(pid_, SIGKILL);
    wait();
  }
}

std::string ChildProcess::describe(int s) {
  if (WIFEXITED(s)) return "exit code " + std::to_string(WEXITSTATUS(s));
  if (WIFSIGNALED(s)) {
    const char* name = strsignal(WTERMSIG(s));
    return "killed by signal " + std::to_string(WTERMSIG(s)) + " (" + (name ? name : "?") + ")";
  }
  return "wait status " + std::to_string(s);
}

std::string selfExecutable() {
  char buffer[4096];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) throw std::system_error(errno, std::generic_category(), "readlink /proc/self/exe");
  return std::string(buffer, static_cast<std::size_t>(n));
}

}  // namespace pitwall::server
