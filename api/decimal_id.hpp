#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace pitwall::api {

// A decimal id as it appears in a URL, a query or a header: 1 to 18 ASCII digits (every such
// number fits an int64, so nothing can overflow), nothing else; no sign, no spaces.
// nullopt for anything else, zero included: callers that take 0 say so.
std::optional<std::int64_t> parseDecimalId(std::string_view text, bool allow_zero = false);

}  // namespace pitwall::api
