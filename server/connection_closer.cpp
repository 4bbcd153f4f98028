#include "server/connection_closer.hpp"

#include <dirent.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cstdlib>
#include <memory>

namespace pitwall::server {

namespace {

struct DirCloser {
  void operator()(DIR* d) const { closedir(d); }
};

// Numeric host and port of a socket address, as cpp-httplib formats them.
bool hostAndPort(const sockaddr_storage& addr, socklen_t len, std::string& host, int& port) {
  char text[NI_MAXHOST];
  if (getnameinfo(reinterpret_cast<const sockaddr*>(&addr), len, text, sizeof text, nullptr, 0,
                  NI_NUMERICHOST) != 0) {
    return false;
  }
  host = text;
  if (addr.ss_family == AF_INET) {
    port = ntohs(reinterpret_cast<const sockaddr_in&>(addr).sin_port);
  } else if (addr.ss_family == AF_INET6) {
    port = ntohs(reinterpret_cast<const sockaddr_in6&>(addr).sin6_port);
  } else {
    return false;
  }
  return true;
}

}  // namespace

bool shutdownConnection(const std::string& remote_addr, int remote_port, int local_port) {
  const std::unique_ptr<DIR, DirCloser> dir(opendir("/proc/self/fd"));
  if (!dir) return false;
  while (const dirent* entry = readdir(dir.get())) {
    char* end = nullptr;
    const long fd = std::strtol(entry->d_name, &end, 10);
    if (end == entry->d_name || *end != '\0' || fd < 3) continue;
    sockaddr_storage local{}, peer{};
    socklen_t local_len = sizeof local, peer_len = sizeof peer;
    std::string host;
    int port = 0;
    if (getsockname(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&local), &local_len) != 0 ||
        !hostAndPort(local, local_len, host, port) || port != local_port) {
      continue;
    }
    if (getpeername(static_cast<int>(fd), reinterpret_cast<sockaddr*>(&peer), &peer_len) != 0 ||
        !hostAndPort(peer, peer_len, host, port) || port != remote_port || host != remote_addr) {
      continue;
    }
    shutdown(static_cast<int>(fd), SHUT_RDWR);
    return true;
  }
  return false;
}

}  // namespace pitwall::server
