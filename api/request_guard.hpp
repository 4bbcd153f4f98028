#pragma once

#include <optional>
#include <set>
#include <string>

// Checks of a request's Host, Origin and Content-Type that run before its body is read: DNS
// rebinding and cross-site request forgery against a server on a laptop's loopback (issue 14
// #7). Each throws the ApiError that answers the request.
namespace pitwall::api {

struct OriginPolicy {
  // The server listens on a loopback address: Host must name loopback (127.0.0.0/8,
  // localhost, [::1]) or one of allowed_hosts. A page of evil.example whose name was rebound to
  // 127.0.0.1 sends Host: evil.example and is refused.
  bool loopback_only = true;
  std::set<std::string> allowed_hosts;    // host names, lower case, without port
  std::set<std::string> allowed_origins;  // "https://pitwall.example.org", lower case
};

// loopback_only from the listen address; hosts and origins from --allowed-hosts/-origins.
OriginPolicy makeOriginPolicy(const std::string& listen_host, const std::set<std::string>& hosts,
                              const std::set<std::string>& origins);

// 403 host_not_allowed. No Host (HTTP/1.0) is let through: a browser always sends one.
void checkHost(const OriginPolicy& policy, const std::optional<std::string>& host);

// For every method but GET/HEAD/OPTIONS: an Origin (browsers send it on cross-site and
// same-site POSTs) must be this server's own (its host[:port] equal to Host) or allowed.
// 403 origin_not_allowed; "Origin: null" (sandboxed frames, file://) is refused too. No Origin
// (curl, the CLI, the regression runner) is let through.
void checkOrigin(const OriginPolicy& policy, const std::string& method,
                 const std::optional<std::string>& origin, const std::optional<std::string>& host);

// Routes with a JSON body take only `application/json` (parameters such as charset allowed):
// a browser's no-cors form or text/plain POST cannot carry one. 415 unsupported_media_type.
void checkJsonContentType(const std::string& method, const std::string& path,
                          const std::optional<std::string>& content_type);

}  // namespace pitwall::api
