#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

#include <nlohmann/json.hpp>

namespace pitwall {

// Deepest nesting of arrays and objects any JSON document of ours may have. nlohmann-json parses
// without recursion, but copying, comparing and dump() of a value recurse once per level: a
// 200 KB body of '[' overflows the stack there. Every document we read (requests, tracks,
// vehicles, race lines, stored rows) is a few levels deep.
inline constexpr int kMaxJsonDepth = 64;

struct JsonDepthExcess {
  std::size_t offset;  // 0-based byte offset of the bracket that went one level too deep
  int line;            // 1-based
  int column;          // 1-based
};

// Scans the raw bytes once (strings and escapes skipped, no allocation) and reports the first
// '[' or '{' that opens level max_depth + 1. Says nothing about whether the text is valid JSON.
std::optional<JsonDepthExcess> findJsonDepthExcess(std::string_view text,
                                                   int max_depth = kMaxJsonDepth);

// Thrown by parseJsonWithinDepth when the document nests deeper than allowed.
class JsonTooDeep : public std::runtime_error {
 public:
  JsonTooDeep(const JsonDepthExcess& where, int max_depth);
  const JsonDepthExcess& where() const { return where_; }

 private:
  JsonDepthExcess where_;
};

// nlohmann::json::parse after the depth scan: throws JsonTooDeep before any value is built,
// nlohmann::json::parse_error for invalid JSON, including a number out of the double range
// (which nlohmann reports as out_of_range; `byte` then is 1-based at the number's start).
nlohmann::json parseJsonWithinDepth(std::string_view text, int max_depth = kMaxJsonDepth);

}  // namespace pitwall
