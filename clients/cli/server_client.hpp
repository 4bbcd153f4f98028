#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace httplib {
class Client;
}

namespace pitwall::cli {

// Exit codes of the commands that talk to a server (in addition to command_line.hpp's).
enum RemoteExitCode : int {
  kExitRejected = 3,     // the server refused the request (4xx); its problem detail is printed
  kExitUnreachable = 5,  // no server, a network error, or a 5xx
  kExitTimeout = 6,      // `wait` ran out of time
  kExitNotDeployed = 7,  // `fetch --track-id`: nothing is deployed, the newest line was written
};

// A failed request: the exit code, and the server's problem+json when it sent one.
class RemoteError : public std::runtime_error {
 public:
  RemoteError(int exit_code, const std::string& message, nlohmann::json problem = nullptr)
      : std::runtime_error(message), exit_code_(exit_code), problem_(std::move(problem)) {}
  int exitCode() const { return exit_code_; }
  const nlohmann::json& problem() const { return problem_; }

 private:
  int exit_code_;
  nlohmann::json problem_;
};

struct HttpReply {
  int status = 0;
  std::string body;
  std::string content_type;
  std::map<std::string, std::string> headers;
};

// A track upload's answer: the track, and whether the server had its content stored already
// (it answers 200 with the stored track then, 201 for a new one).
struct TrackUpload {
  nlohmann::json track;
  bool found_stored = false;
};

// The Pitwall API from the client side: base URL and bearer token from --server/--token or
// PITWALL_SERVER/PITWALL_TOKEN. Non-2xx replies become RemoteError naming what the server said.
class ServerClient {
 public:
  ServerClient(const std::string& base_url, std::optional<std::string> token);
  ~ServerClient();
  ServerClient(const ServerClient&) = delete;
  ServerClient& operator=(const ServerClient&) = delete;

  nlohmann::json getJson(const std::string& path);
  nlohmann::json postJson(const std::string& path, const nlohmann::json& body,
                          const std::string& idempotency_key = "");
  // Raw upload; the filename's extension is passed as the format hint.
  TrackUpload uploadTrack(const std::string& filename, const std::string& content,
                          const std::string& name);
  // Reads the file (RemoteError kExitIoError if it cannot) and uploads it under its base name;
  // an empty `name` means the base name.
  TrackUpload uploadTrackFile(const std::string& path, const std::string& name);
  // Reads a vehicle JSON file (kExitIoError / kExitBadInput) and POSTs it to /v1/vehicles.
  nlohmann::json uploadVehicleFile(const std::string& path);
  // Reads a driven lap's log (kExitIoError) and uploads it to /v1/logs under its base name (an
  // empty `name`: the base name without extension, the server's default); the stored log.
  nlohmann::json uploadLogFile(const std::string& path, const std::string& name);
  HttpReply get(const std::string& path, bool allow_not_modified = false);
  // Streams GET `path` as Server-Sent Events until `on_event` returns false or the server
  // ends the stream. `last_event_id` resumes. Returns false if the connection broke.
  bool streamEvents(
      const std::string& path, std::int64_t& last_event_id,
      const std::function<bool(const std::string& event, const nlohmann::json& data)>& on_event);
  const std::string& baseUrl() const { return base_url_; }

 private:
  // POSTs `content` as the multipart part "file" (and "name" when not empty) to `path`.
  HttpReply uploadFile(const std::string& path, const std::string& filename,
                       const std::string& content, const std::string& name);
  HttpReply check(const std::string& what, int status, std::string body, std::string content_type,
                  bool allow_not_modified);
  std::string base_url_;
  std::optional<std::string> token_;
  std::unique_ptr<httplib::Client> client_;
};

// The bytes of a file to upload; RemoteError with the I/O exit code when it cannot be read.
std::string readFileBytes(const std::string& path);

// --server or $PITWALL_SERVER or http://127.0.0.1:8080; --token or $PITWALL_TOKEN.
std::string serverUrl(const std::optional<std::string>& flag);
std::optional<std::string> serverToken(const std::optional<std::string>& flag);

}  // namespace pitwall::cli
