#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string_view>

#include <nlohmann/json.hpp>

namespace pitwall {

// Deepest nesting of arrays and objects any JSON document of ours may have. nlohmann-json parses
// without recursion, but copying, comparing and dump() of a value recurse once per level: a
// 200 KB body of '[' overflows the stack there. Every document we read (requests, tracks,
// vehicles, race lines, stored rows) is a few levels deep.
inline constexpr int kMaxJsonDepth = 64;
// No bound on the number of elements (files the solver reads have their own size limits).
inline constexpr std::size_t kUnlimitedJsonElements = SIZE_MAX;

struct JsonDepthExcess {
  std::size_t offset;  // 0-based byte offset of the bracket that went one level too deep
  int line;            // 1-based
  int column;          // 1-based
};

// Where a document first breaks a limit, from one scan of its raw bytes (strings and escapes
// skipped, no allocation). Elements are what the parser would allocate a value or a key for:
// every '[' and '{', every string (keys included) and every number or literal, so a valid
// document's DOM has at most that many values. Says nothing about whether the text is valid.
struct JsonLimitExcess {
  enum class Limit { Depth, Elements } limit;
  JsonDepthExcess where;  // the bracket one level too deep, or the first element over the cap
};
std::optional<JsonLimitExcess> findJsonLimitExcess(std::string_view text, int max_depth,
                                                   std::size_t max_elements);

// Reports the first '[' or '{' that opens level max_depth + 1.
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

// Thrown by parseJsonWithinLimits when the document has more elements than allowed.
class JsonTooLarge : public std::runtime_error {
 public:
  JsonTooLarge(const JsonDepthExcess& where, std::size_t max_elements);
  const JsonDepthExcess& where() const { return where_; }
  std::size_t maxElements() const { return max_elements_; }

 private:
  JsonDepthExcess where_;
  std::size_t max_elements_;
};

// nlohmann::json::parse after the scan: throws JsonTooDeep or JsonTooLarge before any value is
// built, nlohmann::json::parse_error for invalid JSON, including a number out of the double
// range (which nlohmann reports as out_of_range; `byte` then is 1-based at the number's start).
// The DOM of a document that passes holds at most max_elements values and keys, so its memory
// is bounded by the text's length and that count, whatever the text is.
nlohmann::json parseJsonWithinLimits(std::string_view text, int max_depth,
                                     std::size_t max_elements);
nlohmann::json parseJsonWithinDepth(std::string_view text, int max_depth = kMaxJsonDepth);

}  // namespace pitwall
