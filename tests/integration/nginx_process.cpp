#include "tests/integration/nginx_process.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace pitwall::testing {

namespace {

constexpr const char* kNginx = "/usr/sbin/nginx";

// A loopback port that was free a moment ago.
int freePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    if (fd >= 0) ::close(fd);
    throw std::runtime_error("no free port");
  }
  ::close(fd);
  return ntohs(addr.sin_port);
}

bool accepts(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  ::close(fd);
  return ok;
}

void replaceOnce(std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) {
    throw std::runtime_error("docker/nginx-pitwall.conf must have exactly one '" + from + "'");
  }
  text.replace(at, from.size(), to);
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace

NginxProcess::NginxProcess(const std::string& config_path, int upstream_port) {
  if (::access(kNginx, X_OK) != 0) {
    throw std::runtime_error(std::string(kNginx) +
                             " not found: docker/install-deps.sh installs Debian's nginx-light");
  }
  std::string site = readTextFile(config_path);
  if (site.empty()) throw std::runtime_error("cannot read " + config_path);
  port_ = freePort();
  replaceOnce(site, "listen 8080;", "listen 127.0.0.1:" + std::to_string(port_) + ";");
  replaceOnce(site, "server pitwall:8080;",
              "server 127.0.0.1:" + std::to_string(upstream_port) + ";");
  const std::string p = dir_.path();
  writeFile(p + "/pitwall.conf", site);
  writeFile(p + "/nginx.conf",
            "daemon off;\nmaster_process off;\nworker_processes 1;\npid " + p +
                "/nginx.pid;\nerror_log " + p +
                "/error.log warn;\nevents { worker_connections 1024; }\nhttp {\n  access_log off;\n"
                "  client_body_temp_path " +
                p + "/body;\n  proxy_temp_path " + p +
                "/proxy;\n"
                "  fastcgi_temp_path " +
                p + "/fastcgi;\n  uwsgi_temp_path " + p +
                "/uwsgi;\n"
                "  scgi_temp_path " +
                p + "/scgi;\n  include " + p + "/pitwall.conf;\n}\n");
  std::vector<std::string> args = {kNginx,           "-p", p + "/",          "-e",
                                   p + "/error.log", "-c", p + "/nginx.conf"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // a crashed test leaves no nginx behind
    if (getppid() != parent) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!accepts(port_)) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      throw std::runtime_error("nginx exited at start:\n" + errorLog());
    }
    if (std::chrono::steady_clock::now() > deadline) {
      throw std::runtime_error("nginx did not listen within 20 s:\n" + errorLog());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

NginxProcess::~NginxProcess() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);  // fast shutdown: the master stops its worker and exits
  for (int i = 0; i < 100; ++i) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(pid_, SIGKILL);
  waitpid(pid_, nullptr, 0);
}

std::string NginxProcess::errorLog() const {
  return readTextFile(dir_.path() + "/error.log");
}

}  // namespace pitwall::testing
