#pragma once

#include <string>
#include <string_view>

namespace pitwall::storage {

// The stores' SQL uses SQLite's `?` and `?N` placeholders; PostgreSQL wants `$N`. Rewrites
// them outside string literals and quoted identifiers: `?` takes the next number, `?N` stays N.
std::string toPostgresPlaceholders(std::string_view sql);

}  // namespace pitwall::storage
