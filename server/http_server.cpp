#include "server/http_server.hpp"

#include <fcntl.h>
#include <httplib.h>
#include <sys/socket.h>

#include <chrono>
#include <iostream>
#include <regex>
#include <thread>

#include "api/client_identity.hpp"
#include "api/decimal_id.hpp"
#include "api/last_event_id.hpp"
#include "api/problem.hpp"
#include "api/request_guard.hpp"
#include "api/routes.hpp"
#include "api/unreadable_request.hpp"
#include "server/bounded_head_server.hpp"
#include "server/request_auth.hpp"
#include "storage/job_store.hpp"

namespace pitwall::server {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Compiled once: a std::regex costs tens of microseconds to build.
const std::regex& patternOf(const api::Route& route) {
  static const std::vector<std::regex> patterns = [] {
    std::vector<std::regex> out;
    for (const api::Route& r : api::apiRoutes()) out.emplace_back(r.pattern);
    return out;
  }();
  return patterns[static_cast<std::size_t>(&route - api::apiRoutes().data())];
}

// The request as the handlers see it. Its body and form parts are moved out of the library's
// request (its own, non-const object), which reads neither after the handler: copies of a
// 16 MB upload are what a server's memory is made of.
api::ApiRequest toApiRequest(const httplib::Request& req, const api::Route& route,
                             std::string client) {
  api::ApiRequest r;
  r.client = std::move(client);
  r.method = req.method;
  r.path = req.path;
  std::smatch match;
  if (std::regex_match(req.path, match, patternOf(route))) {
    for (std::size_t i = 0; i < route.path_params.size() && i + 1 < match.size(); ++i) {
      r.path_params[route.path_params[i]] = match[i + 1];
    }
  }
  for (const auto& [k, v] : req.params) r.query.emplace(k, v);  // keeps the first of repeats
  for (const auto& [k, v] : req.headers) r.headers.emplace(lower(k), v);
  httplib::Request& owned = const_cast<httplib::Request&>(req);
  r.body = std::move(owned.body);
  for (auto& [name, file] : owned.files) {
    r.form.emplace(name, std::make_pair(file.filename, std::move(file.content)));
  }
  return r;
}

// The body is moved, not copied (set_content copies): a race line or a page of a listing is
// megabytes.
void apply(api::ApiResponse response, httplib::Response& res) {
  res.status = response.status;
  for (const auto& [k, v] : response.headers) res.set_header(k, v);
  if (response.content_type.empty()) return;
  res.set_content("", 0, response.content_type);
  res.body = std::move(response.body);
}

void applyProblem(const api::ApiError& error, const httplib::Request& req, httplib::Response& res) {
  apply(api::problemResponse(error, req.path), res);
}

// A request refused before its body was read: the body is still on the connection, so the
// connection must not carry another request (behind a shared proxy the unread body would be
// taken for the next request). The header tells the client; the connection loop ends the
// connection once the response is written.
void rejectEarly(const api::ApiError& error, const httplib::Request& req, httplib::Response& res) {
  applyProblem(error, req, res);
  res.set_header("Connection", "close");
  BoundedHeadServer::closeConnectionAfterResponse();
}

std::optional<std::string> headerOf(const httplib::Request& req, const char* name) {
  if (!req.has_header(name)) return std::nullopt;
  return req.get_header_value(name);
}

// Runs a handler; every exception becomes a problem response here, so nothing a request does
// can reach cpp-httplib's own exception path (which would put what() in a header).
void run(api::ServiceContext& ctx, const api::Route& route, const httplib::Request& req,
         httplib::Response& res, std::string client) {
  try {
    apply(route.handler(ctx, toApiRequest(req, route, std::move(client))), res);
  } catch (const api::ApiError& e) {
    applyProblem(e, req, res);
  } catch (const storage::StorageError& e) {
    std::cerr << "pitwall-server: " << req.method << " " << req.path << ": " << e.what() << "\n";
    if (e.isBusy()) {
      applyProblem(api::ApiError(503, "database_busy", "Database busy",
                                 "the database is busy; retry shortly")
                       .withHeader("Retry-After", "1"),
                   req, res);
    } else if (e.isUnavailable()) {
      applyProblem(api::ApiError(503, "database_unavailable", "Database unavailable",
                                 "the database server cannot be reached; retry shortly")
                       .withHeader("Retry-After", "5"),
                   req, res);
    } else {
      applyProblem(api::ApiError(500, "internal_error", "Internal error",
                                 "storage error; the server log has the details"),
                   req, res);
    }
  } catch (const std::bad_alloc&) {
    // Every request is bounded before its work starts; this is the net under that.
    std::cerr << "pitwall-server: " << req.method << " " << req.path << ": out of memory\n";
    applyProblem(api::ApiError(503, "out_of_memory", "Server out of memory",
                               "the server ran out of memory for this request; retry shortly")
                     .withHeader("Retry-After", "5"),
                 req, res);
  } catch (const std::exception& e) {
    std::cerr << "pitwall-server: " << req.method << " " << req.path << ": " << e.what() << "\n";
    applyProblem(api::ApiError(500, "internal_error", "Internal error",
                               "unexpected error; the server log has the details"),
                 req, res);
  }
}

const api::Route* findRoute(const std::string& method, const std::string& path) {
  for (const api::Route& route : api::apiRoutes()) {
    if (method == route.method && std::regex_match(path, patternOf(route))) return &route;
  }
  return nullptr;
}

// How long a stream waits for a notification before it re-reads the table anyway.
constexpr std::chrono::milliseconds kListeningStreamWait{2000};

std::string sseEvent(const storage::JobEvent& e) {
  return "id: " + std::to_string(e.seq) + "\nevent: " + e.kind + "\ndata: " + e.data + "\n\n";
}

}  // namespace

HttpServer::HttpServer(api::ServiceContext& ctx, HttpOptions options)
    : ctx_(ctx),
      options_(std::move(options)),
      server_(std::make_unique<BoundedHeadServer>(HeadLimits{
          64u << 10,
          std::chrono::milliseconds(static_cast<long long>(options_.head_timeout_s * 1000))})) {
  const int threads = options_.threads;
  // cpp-httplib 0.11 owns the queue it is handed through this factory (its API, not ours).
  server_->new_task_queue = [threads] {
    return new httplib::ThreadPool(static_cast<size_t>(threads));
  };
  server_->set_payload_max_length(ctx_.limits().max_body_bytes);
  server_->set_keep_alive_max_count(1000);
  // The listening socket: not inherited by worker processes, reusable after a restart, and
  // remembered so that bind() can raise the library's backlog of 5.
  server_->set_socket_options([this](socket_t sock) {
    const int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    fcntl(sock, F_SETFD, fcntl(sock, F_GETFD) | FD_CLOEXEC);
    listen_fd_ = sock;
  });
  server_->set_read_timeout(30, 0);
  server_->set_write_timeout(30, 0);

  const api::OriginPolicy policy =
      api::makeOriginPolicy(options_.host, options_.allowed_hosts, options_.allowed_origins);
  server_->set_pre_routing_handler([this, policy](const httplib::Request& req,
                                                  httplib::Response& res) {
    // Range is ignored, as RFC 9110 allows: cpp-httplib 0.11.4 answers many parts with a
    // multipart body built in memory, one copy of the response per part (issue 14 #5: 8 KB of
    // header, 254 MB of answer), and cuts one range out of any response, errors included,
    // under status 200. Every response here is small enough to send whole. The Request is the
    // library's own non-const object.
    const_cast<httplib::Request&>(req).ranges.clear();
    try {
      api::checkHost(policy, headerOf(req, "Host"));
      api::checkOrigin(policy, req.method, headerOf(req, "Origin"), headerOf(req, "Host"));
    } catch (const api::ApiError& e) {
      rejectEarly(e, req, res);
      return httplib::Server::HandlerResponse::Handled;
    }
    // cpp-httplib 0.11.4 checks the size limit against Content-Length only: a chunked or
    // compressed body would pass it (CVE-2025-46728), so such bodies are refused before any
    // byte of them is read.
    if (req.has_header("Transfer-Encoding")) {
      rejectEarly(api::ApiError(411, "length_required", "Length required",
                                "chunked request bodies are not accepted; send Content-Length"),
                  req, res);
      return httplib::Server::HandlerResponse::Handled;
    }
    if (req.has_header("Content-Encoding") &&
        lower(req.get_header_value("Content-Encoding")) != "identity") {
      rejectEarly(api::ApiError(415, "unsupported_encoding", "Unsupported content encoding",
                                "compressed request bodies (Content-Encoding: " +
                                    req.get_header_value("Content-Encoding") +
                                    ") are not accepted; send the file uncompressed"),
                  req, res);
      return httplib::Server::HandlerResponse::Handled;
    }
    if (req.has_header("Content-Length")) {
      const std::string length = req.get_header_value("Content-Length");
      const unsigned long long n = std::strtoull(length.c_str(), nullptr, 10);
      if (n > ctx_.limits().max_body_bytes) {
        rejectEarly(api::ApiError(413, "payload_too_large", "Payload too large",
                                  "request body of " + length + " bytes exceeds the limit of " +
                                      std::to_string(ctx_.limits().max_body_bytes) + " bytes"),
                    req, res);
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    // cpp-httplib parses form-urlencoded bodies itself and refuses them above 8 KiB with a bare
    // 413; curl --data-binary sends exactly that type, so say what to send instead.
    if (req.method == "POST" &&
        req.get_header_value("Content-Type").rfind("application/x-www-form-urlencoded", 0) == 0) {
      rejectEarly(api::ApiError(415, "unsupported_media_type", "Unsupported media type",
                                "request bodies must not be application/x-www-form-urlencoded: "
                                "upload a file as multipart (curl -F file=@track.yaml) or as the "
                                "raw body with its type (curl --data-binary @track.csv -H "
                                "'Content-Type: text/csv'); JSON bodies need "
                                "'Content-Type: application/json'"),
                  req, res);
      return httplib::Server::HandlerResponse::Handled;
    }
    const api::Route* route = findRoute(req.method, req.path);
    if (route && api::takesJsonBody(*route)) {
      try {
        api::checkJsonContentType(req.method, route->openapi_path, headerOf(req, "Content-Type"));
      } catch (const api::ApiError& e) {
        rejectEarly(e, req, res);
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    // The page's own static files hold no data and cannot send a token before they are loaded:
    // with --reads-need-token they stay open so that the page can start and send the token
    // with every API request (docs/web.md). Everything under /v1/ stays closed.
    const bool page_file = !route && !options_.web_root.empty() && req.path.rfind("/v1/", 0) != 0;
    const bool needs_token = route
                                 ? route->write || options_.reads_need_token
                                 : req.method != "GET" || (options_.reads_need_token && !page_file);
    if (needs_token && !options_.token_sha256.empty() &&
        !bearerTokenAccepted(req.get_header_value("Authorization"), options_.token_sha256)) {
      rejectEarly(api::ApiError(401, "unauthorized", "Unauthorized",
                                "this request needs 'Authorization: Bearer <token>' with a "
                                "configured token")
                      .withHeader("WWW-Authenticate", "Bearer realm=\"pitwall\""),
                  req, res);
      return httplib::Server::HandlerResponse::Handled;
    }
    // A body-carrying method to no route, without Content-Length: cpp-httplib 0.11.4 would
    // read the connection until EOF or the read timeout (issue 14 #4). Nothing can be here.
    if (!route && req.method != "GET" && req.method != "HEAD" && req.method != "OPTIONS" &&
        !req.has_header("Content-Length")) {
      rejectEarly(api::ApiError(404, "not_found", "Not found",
                                "no route " + req.method + " " + req.path + " (see /openapi.json)"),
                  req, res);
      return httplib::Server::HandlerResponse::Handled;
    }
    // cpp-httplib answers a POST without Content-Length with a bare 400 before routing; `curl
    // -X POST .../cancel` sends exactly that. Such a request has no body: run it here.
    if (route && route->handler && req.method == "POST" && !req.has_header("Content-Length")) {
      run(ctx_, *route, req, res, clientOf(req));
      return httplib::Server::HandlerResponse::Handled;
    }
    // A request that passed every check: the library appends its body to req.body as it
    // arrives (a multipart body goes to req.files instead); room for all of it at once keeps
    // the string from doubling past twice its size while it grows.
    if (route && req.method == "POST" &&
        req.get_header_value("Content-Type").rfind("multipart/form-data", 0) != 0) {
      const unsigned long long n =
          std::strtoull(req.get_header_value("Content-Length").c_str(), nullptr, 10);
      const_cast<httplib::Request&>(req).body.reserve(static_cast<std::size_t>(n));
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });

  server_->set_error_handler(
      httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;  // ours already
        const int status = res.status;
        if (status == 404) {
          applyProblem(
              api::ApiError(404, "not_found", "Not found",
                            "no route " + req.method + " " + req.path + " (see /openapi.json)"),
              req, res);
        } else if (status == 413) {
          applyProblem(api::ApiError(413, "payload_too_large", "Payload too large",
                                     "request body exceeds the limit"),
                       req, res);
        } else {
          applyProblem(api::unreadableRequest(status, req.get_header_value("Content-Type")), req,
                       res);
        }
        return httplib::Server::HandlerResponse::Handled;
      }));
  server_->set_exception_handler(
      [](const httplib::Request& req, httplib::Response& res, std::exception_ptr) {
        applyProblem(api::ApiError(500, "internal_error", "Internal error",
                                   "unexpected error; the server log has the details"),
                     req, res);
      });
  if (!options_.web_root.empty() && !server_->set_mount_point("/", options_.web_root)) {
    throw std::runtime_error("web root " + options_.web_root + " is not a directory");
  }
  installRoutes();
  installEventStream();
}

HttpServer::~HttpServer() = default;

std::string HttpServer::clientOf(const httplib::Request& req) const {
  std::optional<std::string> token;
  if (!options_.token_sha256.empty()) {
    const std::string authorization = req.get_header_value("Authorization");
    if (bearerTokenAccepted(authorization, options_.token_sha256)) {
      token = api::bearerToken(authorization);
    }
  }
  return api::clientKey(token, req.remote_addr);
}

void HttpServer::installRoutes() {
  for (const api::Route& route : api::apiRoutes()) {
    if (!route.handler) continue;
    const api::Route* r = &route;
    auto handler = [this, r](const httplib::Request& req, httplib::Response& res) {
      run(ctx_, *r, req, res, clientOf(req));
    };
    if (std::string(route.method) == "GET") {
      server_->Get(route.pattern, handler);
    } else {
      server_->Post(route.pattern, handler);
    }
  }
}

void HttpServer::installEventStream() {
  server_->Get(R"(/v1/jobs/(\d+)/events)", [this](const httplib::Request& req,
                                                  httplib::Response& res) {
    std::int64_t job_id = 0;
    std::int64_t after = 0;
    std::unique_ptr<api::EventStreamSlots::Slot> slot;
    try {
      // (\d+) matched: more than 18 digits is no job, not a std::out_of_range 500.
      const std::string id_text = req.matches[1];
      const std::optional<std::int64_t> id = api::parseDecimalId(id_text);
      if (!id) throw api::notFound("job", "no job with id " + id_text.substr(0, 40));
      job_id = *id;
      if (!storage::JobStore(ctx_.db()).find(job_id)) {
        throw api::notFound("job", "no job with id " + std::to_string(job_id));
      }
      std::string last = req.get_header_value("Last-Event-ID");
      if (last.empty() && req.has_param("last_event_id"))
        last = req.get_param_value("last_event_id");
      after = api::parseLastEventId(last);
      slot = ctx_.streamSlots().open(clientOf(req));
    } catch (const api::ApiError& e) {
      applyProblem(e, req, res);
      return;
    } catch (const std::exception& e) {
      applyProblem(api::ApiError(500, "internal_error", "Internal error", "cannot open stream"),
                   req, res);
      return;
    }
    // Held by the provider, so the slot is freed when the library destroys the response.
    struct StreamState {
      StreamState(api::JobWakeups& wakeups, std::int64_t job_id, std::int64_t after,
                  std::unique_ptr<api::EventStreamSlots::Slot> held)
          : watch(wakeups, job_id), last_seq(after), slot(std::move(held)) {}
      api::JobWakeups::Watch watch;
      std::int64_t last_seq;
      std::unique_ptr<api::EventStreamSlots::Slot> slot;
      std::chrono::steady_clock::time_point opened = std::chrono::steady_clock::now();
      std::chrono::steady_clock::time_point last_write = opened;
    };
    auto state = std::make_shared<StreamState>(ctx_.jobWakeups(), job_id, after, std::move(slot));
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, job_id, state](size_t, httplib::DataSink& sink) {
          // Without this check a closed browser tab keeps the provider spinning.
          if (!sink.is_writable()) return false;
          try {
            // Taken before the read: a wake-up for an event committed after it is not lost.
            const std::uint64_t generation = state->watch.generation();
            storage::JobStore jobs(ctx_.db());
            const auto events = jobs.eventsAfter(job_id, state->last_seq, 100);
            for (const storage::JobEvent& e : events) {
              const std::string text = sseEvent(e);
              if (!sink.write(text.data(), text.size())) return false;
              state->last_seq = e.seq;
              state->last_write = std::chrono::steady_clock::now();
            }
            if (events.empty()) {
              const auto job = jobs.find(job_id);
              if (!job || job->terminal()) {
                // The final event is written in the same transaction as the terminal state,
                // so "no more events" after seeing a terminal state means the stream is done.
                if (jobs.eventsAfter(job_id, state->last_seq, 1).empty()) {
                  sink.done();
                  return true;
                }
                return true;
              }
              // Ended after --max-stream-s: the client resumes with Last-Event-ID, and a
              // stream on a job that never runs does not hold its thread for ever.
              if (std::chrono::steady_clock::now() - state->opened >
                  ctx_.limits().max_stream_duration) {
                sink.done();
                return true;
              }
              if (std::chrono::steady_clock::now() - state->last_write > std::chrono::seconds(10)) {
                static const std::string beat = ": heartbeat\n\n";
                if (!sink.write(beat.data(), beat.size())) return false;
                state->last_write = std::chrono::steady_clock::now();
              }
              // With the listener up, a notification wakes us; the timeout only bounds how long
              // a closed client holds this thread. Without it, this is the poll interval.
              api::JobWakeups& wakeups = ctx_.jobWakeups();
              state->watch.wait(generation,
                                wakeups.live() ? kListeningStreamWait : ctx_.limits().stream_poll);
            }
            return true;
          } catch (const std::exception& e) {
            std::cerr << "pitwall-server: event stream of job " << job_id << ": " << e.what()
                      << "\n";
            return false;
          }
        },
        [state](bool) { state->slot.reset(); });
  });
}

int HttpServer::bind() {
  const int port = options_.port == 0
                       ? server_->bind_to_any_port(options_.host)
                       : (server_->bind_to_port(options_.host, options_.port) ? options_.port : -1);
  if (port < 0) {
    throw std::runtime_error("cannot listen on " + options_.host + ":" +
                             std::to_string(options_.port) + " (in use or not allowed)");
  }
  // listen(2) again on a listening socket only changes its backlog (Linux). The library's 5
  // made new connections wait for SYN retransmissions under load: p99 736 ms at 64
  // connections. CPPHTTPLIB_LISTEN_BACKLOG is read where the library was compiled, not here.
  if (listen_fd_ >= 0 && ::listen(listen_fd_, options_.listen_backlog) != 0) {
    throw std::runtime_error("cannot raise the listen backlog to " +
                             std::to_string(options_.listen_backlog));
  }
  return port;
}

void HttpServer::serve() {
  server_->listen_after_bind();
}

void HttpServer::stop() {
  server_->stop();
}

}  // namespace pitwall::server
