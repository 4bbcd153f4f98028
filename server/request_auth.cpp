#include "server/request_auth.hpp"

#include <fstream>
#include <stdexcept>

#include "api/client_identity.hpp"
#include "storage/content_hash.hpp"

namespace pitwall::server {

namespace {

// Compares all bytes whatever the first difference, so timing reveals nothing of the digest.
bool sameDigest(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    diff = static_cast<unsigned char>(diff | (a[i] ^ b[i]));
  }
  return diff == 0;
}

}  // namespace

bool bearerTokenAccepted(const std::string& header, const std::set<std::string>& digests) {
  const std::optional<std::string> token = api::bearerToken(header);
  if (!token) return false;
  const std::string digest = storage::sha256Hex(*token);
  bool accepted = false;
  for (const std::string& d : digests) accepted = sameDigest(digest, d) || accepted;
  return accepted;
}

std::set<std::string> loadTokenDigests(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read token file " + path);
  std::set<std::string> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    bool hex = line.size() == 64;
    for (const char c : line) hex = hex && ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'));
    if (!hex) {
      throw std::runtime_error(path + " line " + std::to_string(number) +
                               ": expected a lower-case hex SHA-256 digest (64 characters); "
                               "make one with `pitwall-server --hash-token`");
    }
    out.insert(line);
  }
  return out;
}

}  // namespace pitwall::server
