#include "clients/cli/server_client.hpp"

#include <httplib.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "clients/cli/event_stream_parser.hpp"

namespace pitwall::cli {

namespace {

std::string baseName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

httplib::Headers headersWith(const std::optional<std::string>& token) {
  httplib::Headers h;
  if (token) h.emplace("Authorization", "Bearer " + *token);
  return h;
}

}  // namespace

std::string readFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RemoteError(4, "cannot read " + path);  // kExitIoError
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::string serverUrl(const std::optional<std::string>& flag) {
  if (flag) return *flag;
  if (const char* env = std::getenv("PITWALL_SERVER"); env && *env) return env;
  return "http://127.0.0.1:8080";
}

std::optional<std::string> serverToken(const std::optional<std::string>& flag) {
  if (flag) return flag;
  if (const char* env = std::getenv("PITWALL_TOKEN"); env && *env) return std::string(env);
  return std::nullopt;
}

ServerClient::ServerClient(const std::string& base_url, std::optional<std::string> token)
    : base_url_(base_url), token_(std::move(token)) {
  while (!base_url_.empty() && base_url_.back() == '/') base_url_.pop_back();
  if (base_url_.rfind("http://", 0) != 0 && base_url_.rfind("https://", 0) != 0) {
    throw RemoteError(2,
                      "--server must be a URL like http://127.0.0.1:8080, got '" + base_url + "'");
  }
  client_ = std::make_unique<httplib::Client>(base_url_);
  client_->set_connection_timeout(5, 0);
  client_->set_read_timeout(60, 0);
  client_->set_write_timeout(60, 0);
  client_->set_keep_alive(true);
}

ServerClient::~ServerClient() = default;

HttpReply ServerClient::check(const std::string& what, int status, std::string body,
                              std::string content_type, bool allow_not_modified) {
  HttpReply reply{status, std::move(body), std::move(content_type), {}};
  if ((status >= 200 && status < 300) || (allow_not_modified && status == 304)) return reply;
  nlohmann::json problem = nlohmann::json::parse(reply.body, nullptr, false);
  std::string detail = problem.is_object() && problem.contains("detail")
                           ? problem.at("detail").get<std::string>()
                           : reply.body.substr(0, 300);
  const int code = status >= 500 ? kExitUnreachable : kExitRejected;
  throw RemoteError(code, what + ": HTTP " + std::to_string(status) + ": " + detail,
                    problem.is_discarded() ? nlohmann::json(nullptr) : problem);
}

HttpReply ServerClient::get(const std::string& path, bool allow_not_modified) {
  auto res = client_->Get(path.c_str(), headersWith(token_));
  if (!res) {
    throw RemoteError(kExitUnreachable, "GET " + base_url_ + path + ": cannot reach the server (" +
                                            httplib::to_string(res.error()) + ")");
  }
  HttpReply reply = check("GET " + path, res->status, res->body,
                          res->get_header_value("Content-Type"), allow_not_modified);
  for (const auto& [k, v] : res->headers) reply.headers.emplace(k, v);
  return reply;
}

nlohmann::json ServerClient::getJson(const std::string& path) {
  return nlohmann::json::parse(get(path).body);
}

nlohmann::json ServerClient::postJson(const std::string& path, const nlohmann::json& body,
                                      const std::string& idempotency_key) {
  httplib::Headers headers = headersWith(token_);
  if (!idempotency_key.empty()) headers.emplace("Idempotency-Key", idempotency_key);
  auto res = client_->Post(path.c_str(), headers, body.dump(), "application/json");
  if (!res) {
    throw RemoteError(kExitUnreachable, "POST " + base_url_ + path + ": cannot reach the server (" +
                                            httplib::to_string(res.error()) + ")");
  }
  return nlohmann::json::parse(check("POST " + path, res->status, res->body, "", false).body);
}

HttpReply ServerClient::uploadFile(const std::string& path, const std::string& filename,
                                   const std::string& content, const std::string& name) {
  httplib::MultipartFormDataItems items = {{"file", content, filename, "application/octet-stream"}};
  if (!name.empty()) items.push_back({"name", name, "", ""});
  auto res = client_->Post(path.c_str(), headersWith(token_), items);
  if (!res) {
    throw RemoteError(kExitUnreachable,
                      "POST " + base_url_ + path + ": " + httplib::to_string(res.error()));
  }
  return check("upload " + filename, res->status, res->body, "", false);
}

TrackUpload ServerClient::uploadTrack(const std::string& filename, const std::string& content,
                                      const std::string& name) {
  const HttpReply reply = uploadFile("/v1/tracks", filename, content, name);
  return {nlohmann::json::parse(reply.body), reply.status == 200};
}

TrackUpload ServerClient::uploadTrackFile(const std::string& path, const std::string& name) {
  return uploadTrack(baseName(path), readFileBytes(path), name.empty() ? baseName(path) : name);
}

nlohmann::json ServerClient::uploadVehicleFile(const std::string& path) {
  const nlohmann::json doc = nlohmann::json::parse(readFileBytes(path), nullptr, false);
  if (doc.is_discarded()) throw RemoteError(kExitRejected, path + " is not valid JSON");
  return postJson("/v1/vehicles", doc);
}

nlohmann::json ServerClient::uploadLogFile(const std::string& path, const std::string& name) {
  return nlohmann::json::parse(
      uploadFile("/v1/logs", baseName(path), readFileBytes(path), name).body);
}

bool ServerClient::streamEvents(
    const std::string& path, std::int64_t& last_event_id,
    const std::function<bool(const std::string&, const nlohmann::json&)>& on_event) {
  httplib::Headers headers = headersWith(token_);
  if (last_event_id > 0) headers.emplace("Last-Event-ID", std::to_string(last_event_id));
  EventStreamParser parser;
  bool stopped = false;
  int status = 0;
  std::string error_body;
  auto res = client_->Get(
      path.c_str(), headers,
      [&](const httplib::Response& r) {
        status = r.status;
        return true;
      },
      [&](const char* data, size_t length) {
        if (status != 200) {
          error_body.append(data, length);
          return true;
        }
        for (const ServerSentEvent& e : parser.feed(std::string_view(data, length))) {
          if (e.id) last_event_id = *e.id;
          const nlohmann::json payload = nlohmann::json::parse(e.data, nullptr, false);
          if (!on_event(e.event, payload)) {
            stopped = true;
            return false;
          }
        }
        return true;
      });
  if (stopped) return true;
  if (!res) return false;  // the connection broke: the caller reconnects with last_event_id
  check("GET " + path, res->status, error_body.empty() ? res->body : error_body, "", false);
  return true;
}

}  // namespace pitwall::cli
