#include "server/bounded_head_stream.hpp"

#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <nlohmann/json.hpp>

namespace pitwall::server {

namespace {

using Clock = std::chrono::steady_clock;

// Rounded up: a wait that ends returns at or after the deadline, never a moment before it.
int millisUntil(Clock::time_point deadline) {
  const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
  return static_cast<int>(std::clamp<long long>(left.count(), 0, 1 << 30));
}

// Waits for `events` on the socket until `deadline`: > 0 ready, 0 timeout, < 0 error.
int waitFor(socket_t sock, short events, Clock::time_point deadline) {
  for (;;) {
    pollfd p{sock, events, 0};
    const int r = ::poll(&p, 1, millisUntil(deadline));
    if (r < 0 && errno == EINTR) continue;
    if (r > 0 && (p.revents & (POLLERR | POLLNVAL))) return -1;
    return r;
  }
}

void describeAddress(const sockaddr_storage& addr, socklen_t length, std::string& ip, int& port) {
  char host[NI_MAXHOST] = {};
  char service[NI_MAXSERV] = {};
  if (getnameinfo(reinterpret_cast<const sockaddr*>(&addr), length, host, sizeof host, service,
                  sizeof service, NI_NUMERICHOST | NI_NUMERICSERV) == 0) {
    ip = host;
    port = std::atoi(service);
  }
}

}  // namespace

BoundedHeadStream::BoundedHeadStream(socket_t sock, HeadLimits limits, Timeouts timeouts)
    : sock_(sock), limits_(limits), timeouts_(timeouts) {
  sockaddr_storage addr{};
  socklen_t length = sizeof addr;
  if (getpeername(sock_, reinterpret_cast<sockaddr*>(&addr), &length) == 0) {
    describeAddress(addr, length, remote_ip_, remote_port_);
  }
  length = sizeof addr;
  if (getsockname(sock_, reinterpret_cast<sockaddr*>(&addr), &length) == 0) {
    describeAddress(addr, length, local_ip_, local_port_);
  }
}

bool BoundedHeadStream::waitForRequest(std::chrono::milliseconds idle,
                                       const std::atomic<socket_t>& server_socket) {
  if (begin_ < end_) return true;  // a pipelined request is in the buffer already
  const Clock::time_point deadline = Clock::now() + idle;
  while (server_socket != INVALID_SOCKET) {
    // Short slices: a stopping server closes its listening socket and joins this thread.
    const Clock::time_point slice =
        std::min(deadline, Clock::now() + std::chrono::milliseconds(50));
    const int r = waitFor(sock_, POLLIN, slice);
    if (r < 0) return false;
    if (r > 0) {
      char byte;
      const ssize_t n = ::recv(sock_, &byte, 1, MSG_PEEK | MSG_DONTWAIT);
      return n > 0;  // 0: the client closed
    }
    if (Clock::now() >= deadline) return false;
  }
  return false;
}

void BoundedHeadStream::beginHead() {
  in_head_ = true;
  head_bytes_ = 0;
  head_line_ = 0;
  line_length_ = 0;
  line_starts_with_cr_ = false;
  head_deadline_ = Clock::now() + limits_.timeout;
}

bool BoundedHeadStream::followHead(char c) {
  if (c == '\n') {
    // The library ends the headers at the first line after the request line that is exactly
    // CRLF (other lines without CR it skips).
    const bool empty_crlf_line = head_line_ > 0 && line_length_ == 1 && line_starts_with_cr_;
    ++head_line_;
    line_length_ = 0;
    return empty_crlf_line;
  }
  if (line_length_ == 0) line_starts_with_cr_ = c == '\r';
  ++line_length_;
  return false;
}

ssize_t BoundedHeadStream::fill(Clock::time_point deadline) {
  begin_ = end_ = 0;
  const int ready = waitFor(sock_, POLLIN, deadline);
  if (ready <= 0) return -1;
  for (;;) {
    const ssize_t n = ::recv(sock_, buffer_, sizeof buffer_, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n > 0) end_ = static_cast<std::size_t>(n);
    return n;
  }
}

ssize_t BoundedHeadStream::read(char* ptr, size_t size) {
  if (refused_) return -1;
  if (begin_ == end_) {
    const Clock::time_point by_read_timeout = Clock::now() + timeouts_.read;
    const Clock::time_point deadline =
        in_head_ ? std::min(head_deadline_, by_read_timeout) : by_read_timeout;
    const ssize_t n = fill(deadline);
    if (n == 0) return 0;
    if (n < 0) {
      if (in_head_ && Clock::now() >= head_deadline_) {
        refuse(408, "request_head_timeout", "Request head too slow",
               "the request line and headers did not arrive within " +
                   std::to_string(limits_.timeout.count()) + " ms (the server's --head-timeout)");
      }
      return -1;
    }
  }
  if (!in_head_) {
    const std::size_t n = std::min(size, end_ - begin_);
    std::memcpy(ptr, buffer_ + begin_, n);
    begin_ += n;
    return static_cast<ssize_t>(n);
  }
  std::size_t n = 0;
  while (n < size && begin_ < end_) {
    if (head_bytes_ >= limits_.max_bytes) {
      if (n > 0) break;  // hand out what came first; the next read refuses
      refuse(431, "request_head_too_large", "Request head too large",
             "the request line and headers are longer than " + std::to_string(limits_.max_bytes) +
                 " bytes");
      return -1;
    }
    const char c = buffer_[begin_++];
    ptr[n++] = c;
    ++head_bytes_;
    if (followHead(c)) {
      in_head_ = false;
      break;
    }
  }
  return static_cast<ssize_t>(n);
}

bool BoundedHeadStream::is_readable() const {
  if (begin_ < end_) return true;
  return waitFor(sock_, POLLIN, Clock::now() + timeouts_.read) > 0;
}

bool BoundedHeadStream::is_writable() const {
  if (refused_) return false;
  if (waitFor(sock_, POLLOUT, Clock::now() + timeouts_.write) <= 0) return false;
  // Alive unless the client has closed: a readable socket with nothing to read is at EOF.
  char byte;
  const ssize_t n = ::recv(sock_, &byte, 1, MSG_PEEK | MSG_DONTWAIT);
  return n != 0 && !(n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR);
}

ssize_t BoundedHeadStream::write(const char* ptr, size_t size) {
  if (refused_) return -1;
  if (waitFor(sock_, POLLOUT, Clock::now() + timeouts_.write) <= 0) return -1;
  for (;;) {
    const ssize_t n = ::send(sock_, ptr, size, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    return n;
  }
}

void BoundedHeadStream::get_remote_ip_and_port(std::string& ip, int& port) const {
  ip = remote_ip_;
  port = remote_port_;
}

void BoundedHeadStream::get_local_ip_and_port(std::string& ip, int& port) const {
  ip = local_ip_;
  port = local_port_;
}

void BoundedHeadStream::refuse(int status, const char* type, const char* title,
                               const std::string& detail) {
  const std::string body = nlohmann::json{{"type", std::string("/problems/") + type},
                                          {"title", title},
                                          {"status", status},
                                          {"detail", detail},
                                          {"max_bytes", limits_.max_bytes},
                                          {"timeout_ms", limits_.timeout.count()}}
                               .dump();
  const std::string response = "HTTP/1.1 " + std::to_string(status) + " " + title +
                               "\r\nContent-Type: application/problem+json\r\nContent-Length: " +
                               std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" + body;
  std::size_t sent = 0;
  while (sent < response.size() && waitFor(sock_, POLLOUT, Clock::now() + timeouts_.write) > 0) {
    const ssize_t n = ::send(sock_, response.data() + sent, response.size() - sent, MSG_NOSIGNAL);
    if (n <= 0 && errno != EINTR) break;
    if (n > 0) sent += static_cast<std::size_t>(n);
  }
  refused_ = true;
}

void BoundedHeadStream::drainAfterRefusal() {
  ::shutdown(sock_, SHUT_WR);
  const Clock::time_point deadline = Clock::now() + std::chrono::seconds(2);
  while (waitFor(sock_, POLLIN, deadline) > 0) {
    const ssize_t n = ::recv(sock_, buffer_, sizeof buffer_, 0);
    if (n <= 0 && !(n < 0 && errno == EINTR)) break;
  }
}

}  // namespace pitwall::server
