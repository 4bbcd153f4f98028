#include "solver/json/json_depth.hpp"

#include <string>

namespace pitwall {

namespace {

// The characters that can start a number or a literal (true, false, null), and those that can
// continue one: a run of them is one element.
bool startsScalar(char c) {
  return c == '-' || (c >= '0' && c <= '9') || c == 't' || c == 'f' || c == 'n';
}
bool continuesScalar(char c) {
  return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '.' ||
         c == '+' || c == '-';
}

}  // namespace

std::optional<JsonLimitExcess> findJsonLimitExcess(std::string_view text, int max_depth,
                                                   std::size_t max_elements) {
  int depth = 0;
  int line = 1;
  std::size_t line_start = 0;
  std::size_t elements = 0;
  bool in_string = false;
  bool in_scalar = false;
  const auto at = [&](std::size_t i) {
    return JsonDepthExcess{i, line, static_cast<int>(i - line_start) + 1};
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;  // the escaped character cannot end the string
      } else if (c == '"') {
        in_string = false;
      } else if (c == '\n') {  // invalid inside a string, but keep the line count right
        ++line;
        line_start = i + 1;
      }
      continue;
    }
    if (in_scalar && continuesScalar(c)) continue;
    in_scalar = false;
    bool element = false;
    switch (c) {
      case '"':
        in_string = true;
        element = true;
        break;
      case '[':
      case '{':
        if (++depth > max_depth) return JsonLimitExcess{JsonLimitExcess::Limit::Depth, at(i)};
        element = true;
        break;
      case ']':
      case '}':
        if (depth > 0) --depth;
        break;
      case '\n':
        ++line;
        line_start = i + 1;
        break;
      default:
        if (startsScalar(c)) {
          in_scalar = true;
          element = true;
        }
        break;
    }
    if (element && ++elements > max_elements) {
      return JsonLimitExcess{JsonLimitExcess::Limit::Elements, at(i)};
    }
  }
  return std::nullopt;
}

std::optional<JsonDepthExcess> findJsonDepthExcess(std::string_view text, int max_depth) {
  const auto excess = findJsonLimitExcess(text, max_depth, kUnlimitedJsonElements);
  if (!excess) return std::nullopt;
  return excess->where;
}

JsonTooDeep::JsonTooDeep(const JsonDepthExcess& where, int max_depth)
    : std::runtime_error("JSON nested deeper than " + std::to_string(max_depth) +
                         " levels at line " + std::to_string(where.line) + ", column " +
                         std::to_string(where.column)),
      where_(where) {}

JsonTooLarge::JsonTooLarge(const JsonDepthExcess& where, std::size_t max_elements)
    : std::runtime_error("JSON with more than " + std::to_string(max_elements) +
                         " elements (values and keys): the one past the limit is at line " +
                         std::to_string(where.line) + ", column " + std::to_string(where.column)),
      where_(where),
      max_elements_(max_elements) {}

nlohmann::json parseJsonWithinLimits(std::string_view text, int max_depth,
                                     std::size_t max_elements) {
  if (const auto excess = findJsonLimitExcess(text, max_depth, max_elements)) {
    if (excess->limit == JsonLimitExcess::Limit::Depth) throw JsonTooDeep(excess->where, max_depth);
    throw JsonTooLarge(excess->where, max_elements);
  }
  try {
    return nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::out_of_range& e) {
    // A number beyond double (1e400) is out_of_range 406, not a parse_error: found by
    // fuzzing, it reached the handlers as a 500. Report it as a parse error at the number,
    // which the message quotes ("number overflow parsing '1e400'").
    const std::string what = e.what();
    const std::size_t open = what.find('\'');
    const std::size_t close = what.rfind('\'');
    std::size_t byte = 0;
    if (open != std::string::npos && close > open) {
      const std::size_t at = text.find(what.substr(open + 1, close - open - 1));
      if (at != std::string_view::npos) byte = at + 1;
    }
    throw nlohmann::json::parse_error::create(
        101, byte,
        "number out of range" + (open != std::string::npos ? ": " + what.substr(open) : ""),
        nullptr);
  }
}

nlohmann::json parseJsonWithinDepth(std::string_view text, int max_depth) {
  return parseJsonWithinLimits(text, max_depth, kUnlimitedJsonElements);
}

}  // namespace pitwall
