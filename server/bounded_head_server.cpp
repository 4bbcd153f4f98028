#include "server/bounded_head_server.hpp"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include "server/bounded_head_stream.hpp"

namespace pitwall::server {

namespace {

// A handler and the loop that called the library for its request run on one pool thread.
thread_local bool close_after_response = false;

std::chrono::microseconds duration(time_t sec, time_t usec) {
  return std::chrono::seconds(sec) + std::chrono::microseconds(usec);
}

}  // namespace

void BoundedHeadServer::closeConnectionAfterResponse() {
  close_after_response = true;
}

bool BoundedHeadServer::process_and_close_socket(socket_t sock) {
  // Small responses are written as header and body apart: without this the body waited for the
  // client's delayed ACK (40 ms).
  const int yes = 1;
  setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  bool ok = false;
  {
    BoundedHeadStream stream(sock, limits_,
                             {duration(read_timeout_sec_, read_timeout_usec_),
                              duration(write_timeout_sec_, write_timeout_usec_)});
    for (std::size_t left = keep_alive_max_count_; left > 0; --left) {
      if (!stream.waitForRequest(std::chrono::seconds(keep_alive_timeout_sec_), svr_sock_)) break;
      stream.beginHead();
      close_after_response = false;
      bool connection_closed = false;
      ok = process_request(stream, left == 1, connection_closed, {});
      if (!ok || connection_closed || close_after_response || stream.refused()) break;
    }
    close_after_response = false;
    if (stream.refused()) stream.drainAfterRefusal();
  }
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return ok;
}

}  // namespace pitwall::server
