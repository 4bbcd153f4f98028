#pragma once

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <string>

#include "server/bounded_head_server.hpp"

namespace pitwall::server {

// One client connection as the library reads it (httplib::Stream), with its own read buffer.
// While a request's head is read, read() gives out at most HeadLimits::max_bytes and waits at
// most until the head's deadline; it follows the lines it hands out (the head ends at the first
// empty CRLF line after the request line, as the library's reader sees it), so a body is read
// with the library's ordinary read timeout. Past a limit it writes the refusal itself, then
// fails every read and write, which ends the library's request and this connection.
class BoundedHeadStream : public httplib::Stream {
 public:
  struct Timeouts {
    std::chrono::microseconds read;
    std::chrono::microseconds write;
  };
  BoundedHeadStream(socket_t sock, HeadLimits limits, Timeouts timeouts);

  // Waits up to `idle` for the first byte of the next request; false at the timeout, when the
  // client closed, or once `server_socket` is closed (the server stops).
  bool waitForRequest(std::chrono::milliseconds idle, const std::atomic<socket_t>& server_socket);
  // The next bytes read are a new request's head.
  void beginHead();
  // The head broke a limit; the client has had its answer.
  bool refused() const { return refused_; }
  // After a refusal: the client may still be sending; read and drop what comes for a moment so
  // that closing does not reset the connection before it has read the answer.
  void drainAfterRefusal();

  bool is_readable() const override;
  bool is_writable() const override;
  ssize_t read(char* ptr, size_t size) override;
  ssize_t write(const char* ptr, size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override;
  void get_local_ip_and_port(std::string& ip, int& port) const override;
  socket_t socket() const override { return sock_; }

 private:
  using Clock = std::chrono::steady_clock;
  // Fills the empty buffer from the socket, waiting until `deadline`: bytes read, 0 at EOF, -1
  // on an error or the timeout.
  ssize_t fill(Clock::time_point deadline);
  // Follows the head through the bytes handed out; true when they end it.
  bool followHead(char c);
  void refuse(int status, const char* type, const char* title, const std::string& detail);

  socket_t sock_;
  HeadLimits limits_;
  Timeouts timeouts_;
  std::string remote_ip_, local_ip_;
  int remote_port_ = 0, local_port_ = 0;
  char buffer_[16384];
  std::size_t begin_ = 0, end_ = 0;
  bool in_head_ = false;
  std::size_t head_bytes_ = 0;
  Clock::time_point head_deadline_{};
  int head_line_ = 0;            // 0: the request line
  std::size_t line_length_ = 0;  // bytes of the current line so far
  bool line_starts_with_cr_ = false;
  bool refused_ = false;
};

}  // namespace pitwall::server
