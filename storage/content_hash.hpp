#pragma once

#include <string>
#include <string_view>

namespace pitwall::storage {

// Lower-case hex SHA-256 (OpenSSL): ETags, upload fingerprints and token digests.
std::string sha256Hex(std::string_view bytes);

// SHA-256 of an uploaded text file's canonical form, which every track reader reads alike: CRLF
// as LF, no spaces, tabs or CRs at the end of a line, no blank lines or whitespace at the end of
// the file. The same track saved on Windows, or with a trailing newline, has the same hash; any
// other change of a byte is another track. Hashed in one pass, without a copy of the file.
std::string canonicalTextSha256(std::string_view bytes);

}  // namespace pitwall::storage
