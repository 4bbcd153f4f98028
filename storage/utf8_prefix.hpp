#pragma once

#include <cstddef>
#include <string>

namespace pitwall::storage {

// At most `bytes` bytes of `text`, cut at a character boundary: stored names are UTF-8 text,
// and PostgreSQL refuses a string that ends in half a character.
std::string utf8Prefix(const std::string& text, std::size_t bytes);

}  // namespace pitwall::storage
