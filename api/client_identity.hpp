#pragma once

#include <optional>
#include <string>

namespace pitwall::api {

// Whom a request's quotas are charged to. With a bearer token the server accepted: the token
// ("token:" and 16 hex digits of a hash that is not the token's digest in --token-file, so the
// database holds nothing a token file holds). Without one: the client's address ("addr:" and
// the address). A token that is not configured is no identity: it would give every request a
// fresh quota.
std::string clientKey(const std::optional<std::string>& accepted_bearer_token,
                      const std::string& remote_addr);

// The token of an "Authorization: Bearer TOKEN" header; nullopt for any other header.
std::optional<std::string> bearerToken(const std::string& authorization);

}  // namespace pitwall::api
