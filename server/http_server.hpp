#pragma once

#include <functional>
#include <memory>
#include <set>
#include <string>

#include "api/service_context.hpp"

namespace httplib {
class Server;
struct Request;
}  // namespace httplib

namespace pitwall::server {

struct HttpOptions {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0 = any free port (printed at start)
  // cpp-httplib serves a keep-alive connection on one thread until it closes: this is the
  // number of connections served at once.
  int threads = 64;
  std::set<std::string> token_sha256;  // empty: no token needed
  bool reads_need_token = false;
  std::string web_root;  // static files served at /, empty = none
  // Host names (besides loopback) and page origins accepted by the Host/Origin checks
  // (api/request_guard.hpp); needed when a proxy serves the API under its own name.
  std::set<std::string> allowed_hosts;
  std::set<std::string> allowed_origins;
  // listen(2) backlog; cpp-httplib 0.11.4's compiled library listens with 5.
  int listen_backlog = 1024;
  // A request's line and headers: at most 64 KiB, within this many seconds of the first byte
  // (server/bounded_head_server.hpp).
  double head_timeout_s = 10;
};

// The HTTP boundary: translates requests to api:: handlers, and every failure to
// application/problem+json. Owns the cpp-httplib server.
class HttpServer {
 public:
  HttpServer(api::ServiceContext& ctx, HttpOptions options);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  int bind();    // returns the port; throws when it cannot bind
  void serve();  // blocks until stop()
  void stop();

 private:
  void installRoutes();
  void installEventStream();
  // The request's quota key: its bearer token when the server accepts it, else its address.
  std::string clientOf(const httplib::Request& req) const;
  api::ServiceContext& ctx_;
  HttpOptions options_;
  std::unique_ptr<httplib::Server> server_;
  int listen_fd_ = -1;  // the library's listening socket, seen through set_socket_options
};

}  // namespace pitwall::server
