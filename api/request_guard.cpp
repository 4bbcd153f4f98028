#include "api/request_guard.hpp"

#include <algorithm>
#include <cctype>

#include "api/problem.hpp"

namespace pitwall::api {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

// "Example.org:8080" -> "example.org"; "[::1]:80" -> "[::1]".
std::string hostName(const std::string& host_port) {
  const std::string h = lower(trim(host_port));
  if (!h.empty() && h.front() == '[') {
    const std::size_t close = h.find(']');
    return close == std::string::npos ? h : h.substr(0, close + 1);
  }
  const std::size_t colon = h.find(':');
  return colon == std::string::npos ? h : h.substr(0, colon);
}

bool isLoopbackName(const std::string& name) {
  if (name == "localhost" || name == "[::1]" || name == "::1") return true;
  // 127.0.0.0/8 as a numeric address only: "127.0.0.1.evil.example" is a DNS name.
  return name.rfind("127.", 0) == 0 && name.find_first_not_of("0123456789.") == std::string::npos;
}

// What is shown of a header value in a message: printable, at most 100 characters.
std::string shown(const std::string& value) {
  std::string out;
  for (const char c : value.substr(0, 100)) {
    out += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? '?' : c;
  }
  return value.size() > 100 ? out + "..." : out;
}

}  // namespace

OriginPolicy makeOriginPolicy(const std::string& listen_host, const std::set<std::string>& hosts,
                              const std::set<std::string>& origins) {
  OriginPolicy policy;
  policy.loopback_only = isLoopbackName(hostName(listen_host));
  for (const std::string& h : hosts) policy.allowed_hosts.insert(hostName(h));
  for (const std::string& o : origins) policy.allowed_origins.insert(lower(trim(o)));
  return policy;
}

void checkHost(const OriginPolicy& policy, const std::optional<std::string>& host) {
  if (!host) return;
  const std::string name = hostName(*host);
  if (isLoopbackName(name) || policy.allowed_hosts.count(name)) return;
  if (!policy.loopback_only && policy.allowed_hosts.empty()) return;
  throw ApiError(403, "host_not_allowed", "Host not allowed",
                 "Host '" + shown(*host) +
                     "' is not a name of this server (loopback, or one of --allowed-hosts)",
                 nlohmann::json{{"header", "Host"}});
}

void checkOrigin(const OriginPolicy& policy, const std::string& method,
                 const std::optional<std::string>& origin, const std::optional<std::string>& host) {
  if (!origin || method == "GET" || method == "HEAD" || method == "OPTIONS") return;
  const std::string o = lower(trim(*origin));
  if (policy.allowed_origins.count(o)) return;
  const std::size_t scheme_end = o.find("://");
  if (o != "null" && scheme_end != std::string::npos && host &&
      o.substr(scheme_end + 3) == lower(trim(*host))) {
    return;  // same origin: the web page this server serves
  }
  throw ApiError(403, "origin_not_allowed", "Origin not allowed",
                 "a " + method + " from the page at '" + shown(*origin) +
                     "' is refused: only this server's own page (or one of --allowed-origins) may "
                     "send writes",
                 nlohmann::json{{"header", "Origin"}});
}

void checkJsonContentType(const std::string& method, const std::string& path,
                          const std::optional<std::string>& content_type) {
  const std::string type =
      content_type ? lower(trim(content_type->substr(0, content_type->find(';')))) : std::string();
  if (type == "application/json") return;
  throw ApiError(415, "unsupported_media_type", "Unsupported media type",
                 method + " " + path + " takes a JSON body with 'Content-Type: application/json'" +
                     (content_type ? ", got '" + shown(*content_type) + "'" : ", got none"),
                 nlohmann::json{{"header", "Content-Type"}});
}

}  // namespace pitwall::api
