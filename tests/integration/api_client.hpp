#pragma once

#include <httplib.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pitwall::testing {

using nlohmann::json;

// Generous: the sanitizer build runs the solver about three times slower, and the machine is
// shared.
inline constexpr std::chrono::seconds kJobTimeout{240};

// A client for the server on 127.0.0.1:port with timeouts that suit slow CI machines.
std::unique_ptr<httplib::Client> makeClient(int port);

// The body as JSON; a test failure (and null) when it is not.
json bodyJson(const httplib::Result& r);
// "Where" text for assertion messages: status and body, or the transport error.
std::string describe(const httplib::Result& r);

// Checks that a response is an RFC 9457 problem with this status and type ("/problems/<type>").
::testing::AssertionResult isProblem(const httplib::Result& r, int status, const std::string& type);

std::string fsgPath();
std::string readFsg();

// POST /v1/tracks as multipart; returns the created track (201 expected).
json uploadTrackMultipart(httplib::Client& c, const std::string& content,
                          const std::string& filename, const std::string& name);
json uploadFsg(httplib::Client& c);

// POST /v1/jobs; the response as is.
httplib::Result postJob(httplib::Client& c, const json& body, const httplib::Headers& headers = {});
// POST /v1/jobs, expects 202, returns the job.
json submitJob(httplib::Client& c, const json& body);
json getJob(httplib::Client& c, std::int64_t id);

// Polls GET /v1/jobs/{id} until `done` holds or the timeout passes (then returns the last job
// and records a test failure).
json waitForJob(httplib::Client& c, std::int64_t id, const std::function<bool(const json&)>& done,
                std::chrono::seconds timeout = kJobTimeout);
json waitForTerminal(httplib::Client& c, std::int64_t id,
                     std::chrono::seconds timeout = kJobTimeout);
bool isTerminal(const std::string& state);

// The `items` of a list endpoint (GET path), which must answer 200.
json listItems(httplib::Client& c, const std::string& path);

struct SseEvent {
  std::optional<std::int64_t> id;
  std::string event;
  std::string data;
};

// Incremental text/event-stream parser (comments and heartbeats are skipped).
class SseParser {
 public:
  // Feeds bytes; returns the events completed by them.
  std::vector<SseEvent> feed(const char* data, std::size_t size);

 private:
  std::string buffer_;
};

struct SseStream {
  int status = 0;
  std::string content_type;
  std::vector<SseEvent> events;
  bool ended_by_server = false;  // the server ended the stream (not our callback)
  bool cut = false;              // the connection was closed in the middle of the stream
};

// GET /v1/jobs/{id}/events, optionally with Last-Event-ID; calls `on_event` for each event and
// stops when it returns false, or when the server ends the stream. A stream cut off (the
// connection closed without the end of the chunked body) is a test failure unless `may_be_cut`.
SseStream readEvents(int port, std::int64_t job_id, std::optional<std::int64_t> last_event_id = {},
                     const std::function<bool(const SseEvent&)>& on_event = {},
                     bool may_be_cut = false, const httplib::Headers& extra_headers = {});

// Follows the stream of a job until its first "iteration" event (the solve is running).
void waitForFirstIteration(int port, std::int64_t job_id);

}  // namespace pitwall::testing
