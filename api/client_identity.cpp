#include "api/client_identity.hpp"

#include "storage/content_hash.hpp"

namespace pitwall::api {

std::string clientKey(const std::optional<std::string>& accepted_bearer_token,
                      const std::string& remote_addr) {
  if (accepted_bearer_token) {
    return "token:" +
           storage::sha256Hex("pitwall quota key\n" + *accepted_bearer_token).substr(0, 16);
  }
  return "addr:" + remote_addr;
}

std::optional<std::string> bearerToken(const std::string& authorization) {
  static const std::string prefix = "Bearer ";
  if (authorization.size() <= prefix.size() ||
      authorization.compare(0, prefix.size(), prefix) != 0) {
    return std::nullopt;
  }
  return authorization.substr(prefix.size());
}

}  // namespace pitwall::api
