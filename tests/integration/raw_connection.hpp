#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pitwall::testing {

// A TCP connection to the server (RAII), for requests httplib::Client will not send as we want.
class RawConnection {
 public:
  // `source`: the local address to connect from (any 127.x.y.z is this machine too), so a
  // test can be two clients by address.
  explicit RawConnection(int port, const char* source = nullptr)
      : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    if (fd_ < 0) throw std::runtime_error("socket failed");
    timeval timeout{30, 0};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    if (source) {
      sockaddr_in local{};
      local.sin_family = AF_INET;
      if (inet_pton(AF_INET, source, &local.sin_addr) != 1 ||
          ::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
        ::close(fd_);
        throw std::runtime_error(std::string("cannot bind ") + source);
      }
    }
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      throw std::runtime_error("connect failed");
    }
  }
  ~RawConnection() { ::close(fd_); }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  void send(const std::string& bytes) {
    std::size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return;  // the server may close early: what it answered is still readable
      sent += static_cast<std::size_t>(n);
    }
  }

  // Sends what it can of `bytes`; false once the server has closed the connection.
  bool sendSome(const std::string& bytes) {
    std::size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    return true;
  }

  // No more bytes from this side (the server sees EOF).
  void shutdownWrite() { ::shutdown(fd_, SHUT_WR); }

  // Everything until the server closes the connection (or 30 s pass without a byte).
  std::string readUntilClosed() {
    std::string data;
    char buffer[4096];
    for (;;) {
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) break;
      data.append(buffer, static_cast<std::size_t>(n));
    }
    return data;
  }

  // True when the server has closed its side: recv returns 0 (not a timeout).
  bool closedByServer(int seconds) {
    timeval timeout{seconds, 0};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    char buffer[4096];
    for (;;) {
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n == 0) return true;
      if (n < 0) return false;
    }
  }

  // Without waiting: true once the server has closed (or reset) the connection. Data that
  // arrived meanwhile is read and dropped.
  bool peerClosed() {
    char buffer[4096];
    for (;;) {
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, MSG_DONTWAIT);
      if (n == 0) return true;
      if (n < 0) return errno != EAGAIN && errno != EWOULDBLOCK;
    }
  }

  // Reads one response: status and body (by Content-Length); lastHead() has its headers.
  std::pair<int, std::string> response() {
    std::string data;
    char buffer[4096];
    std::size_t head_end = std::string::npos;
    std::size_t length = 0;
    for (;;) {
      if (head_end == std::string::npos) {
        head_end = data.find("\r\n\r\n");
        if (head_end != std::string::npos) {
          const std::string head = data.substr(0, head_end);
          last_head_ = head;
          const std::size_t cl = head.find("Content-Length: ");
          if (cl != std::string::npos) length = std::stoul(head.substr(cl + 16));
        }
      }
      if (head_end != std::string::npos && data.size() >= head_end + 4 + length) break;
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) break;
      data.append(buffer, static_cast<std::size_t>(n));
    }
    if (data.rfind("HTTP/1.1 ", 0) != 0) return {0, data};
    const int status = std::stoi(data.substr(9, 3));
    return {status, head_end == std::string::npos ? "" : data.substr(head_end + 4, length)};
  }

  int fd() const { return fd_; }

  // Status line and headers of the last response() read.
  const std::string& lastHead() const { return last_head_; }

 private:
  int fd_;
  std::string last_head_;
};

// `count` uploads of 16 MiB to POST /v1/tracks, each stalled 1 KiB before its end: the
// server holds their bodies for as long as the connections are open.
inline std::vector<std::unique_ptr<RawConnection>> stalledUploads(int port, int count) {
  std::vector<std::unique_ptr<RawConnection>> stalled;
  const std::string chunk(1 << 20, 'x');
  for (int i = 0; i < count; ++i) {
    stalled.push_back(std::make_unique<RawConnection>(port));
    stalled.back()->send(
        "POST /v1/tracks?filename=big.csv HTTP/1.1\r\nHost: 127.0.0.1\r\n"
        "Content-Type: text/csv\r\nContent-Length: " +
        std::to_string(16 << 20) + "\r\n\r\n");
    for (int mb = 0; mb < 15; ++mb) stalled.back()->send(chunk);
    stalled.back()->send(chunk.substr(0, chunk.size() - 1024));
  }
  return stalled;
}

}  // namespace pitwall::testing
