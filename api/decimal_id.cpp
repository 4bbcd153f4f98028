#include "api/decimal_id.hpp"

namespace pitwall::api {

std::optional<std::int64_t> parseDecimalId(std::string_view text, bool allow_zero) {
  if (text.empty() || text.size() > 18) return std::nullopt;
  std::int64_t value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + (c - '0');
  }
  if (value == 0 && !allow_zero) return std::nullopt;
  return value;
}

}  // namespace pitwall::api
