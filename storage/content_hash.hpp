#pragma once

#include <string>
#include <string_view>

namespace pitwall::storage {

// Lower-case hex SHA-256 (OpenSSL): ETags, upload fingerprints and token digests.
std::string sha256Hex(std::string_view bytes);

}  // namespace pitwall::storage
