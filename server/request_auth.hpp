#pragma once

#include <set>
#include <string>

namespace pitwall::server {

// "Bearer <token>" whose SHA-256 is one of the configured digests. Only digests are kept in
// memory and in config, so a token never sits in plain text anywhere the server writes.
bool bearerTokenAccepted(const std::string& authorization_header,
                         const std::set<std::string>& token_sha256);

// Reads digests from a file: one lower-case hex SHA-256 per line, '#' comments. Throws
// std::runtime_error naming the line of a malformed digest.
std::set<std::string> loadTokenDigests(const std::string& path);

}  // namespace pitwall::server
