#include "storage/utf8_prefix.hpp"

namespace pitwall::storage {

std::string utf8Prefix(const std::string& text, std::size_t bytes) {
  if (text.size() <= bytes) return text;
  std::size_t end = bytes;
  // A continuation byte (10xxxxxx) at the cut means the character before it is cut in two.
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return text.substr(0, end);
}

}  // namespace pitwall::storage
