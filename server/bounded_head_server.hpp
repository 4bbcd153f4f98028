#pragma once

#include <httplib.h>

#include <chrono>
#include <cstddef>

namespace pitwall::server {

// How much of a request's line and headers a client may send, and how fast.
struct HeadLimits {
  std::size_t max_bytes = 64u << 10;
  std::chrono::milliseconds timeout{10000};  // from the head's first byte to its blank line
};

// cpp-httplib 0.11.4 with a bounded request head. The library reads a request line and headers
// into memory with no bound on either (512 MiB in one request line took a server under a 3 GB
// cap down) and a read timeout that restarts with every byte (slowloris). It lets a subclass
// replace the connection loop (Server::process_and_close_socket) and parse requests from any
// Stream (Server::process_request): this loop hands the library a stream of the socket that
// gives out at most `max_bytes` of each request's head, within `timeout` of its first byte.
// Past either, the client gets 431 or 408 as problem+json and the connection ends; everything
// the library does with the bytes it is given (parsing, routing, bodies, responses, event
// streams) is its own.
class BoundedHeadServer : public httplib::Server {
 public:
  explicit BoundedHeadServer(HeadLimits limits) : limits_(limits) {}

  // Called by a handler (on the connection's thread): the connection ends once the response
  // to this request is written, whatever the client asked for. A request refused before its
  // body was read must not leave that body to be taken for the next request.
  static void closeConnectionAfterResponse();

 private:
  bool process_and_close_socket(socket_t sock) override;
  HeadLimits limits_;
};

}  // namespace pitwall::server
