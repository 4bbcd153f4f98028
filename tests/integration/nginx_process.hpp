#pragma once

#include <sys/types.h>

#include <string>

#include "tests/integration/server_process.hpp"

namespace pitwall::testing {

// Debian's nginx (/usr/sbin/nginx) with the project's docker/nginx-pitwall.conf in front of a
// server on 127.0.0.1:upstream_port, as an unprivileged child process: its prefix, temp folders,
// pid and error log live in a temporary directory; one process (master_process off), so that
// it dies with the test. The config is used as shipped, with only its
// `listen 8080;` and `server pitwall:8080;` lines pointed at loopback ports (the constructor
// throws if either line is missing). Stopped (SIGTERM, reaped) by the destructor.
class NginxProcess {
 public:
  NginxProcess(const std::string& config_path, int upstream_port);
  ~NginxProcess();
  NginxProcess(const NginxProcess&) = delete;
  NginxProcess& operator=(const NginxProcess&) = delete;

  int port() const { return port_; }
  std::string errorLog() const;

 private:
  TempDir dir_;
  pid_t pid_ = -1;
  int port_ = 0;
};

}  // namespace pitwall::testing
