#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pitwall::api {

// What a route handler sees of an HTTP request: enough to test the handlers without a socket.
struct ApiRequest {
  std::string method;
  std::string path;
  std::map<std::string, std::string> path_params;  // {id} and friends
  std::map<std::string, std::string> query;        // first value of each key
  std::map<std::string, std::string> headers;      // keys lower-case
  std::string body;
  // multipart/form-data parts by field name: (filename, content)
  std::map<std::string, std::pair<std::string, std::string>> form;
  // Whom its quotas are charged to (api/client_identity.hpp); the server sets it.
  std::string client = "local";

  std::optional<std::string> header(const std::string& lower_name) const;
  std::optional<std::string> queryValue(const std::string& key) const;
};

struct ApiResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
};

}  // namespace pitwall::api
