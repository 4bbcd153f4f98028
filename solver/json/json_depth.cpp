#include "solver/json/json_depth.hpp"

#include <string>

namespace pitwall {

std::optional<JsonDepthExcess> findJsonDepthExcess(std::string_view text, int max_depth) {
  int depth = 0;
  int line = 1;
  std::size_t line_start = 0;
  bool in_string = false;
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
    switch (c) {
      case '"':
        in_string = true;
        break;
      case '[':
      case '{':
        if (++depth > max_depth) {
          return JsonDepthExcess{i, line, static_cast<int>(i - line_start) + 1};
        }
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
        break;
    }
  }
  return std::nullopt;
}

JsonTooDeep::JsonTooDeep(const JsonDepthExcess& where, int max_depth)
    : std::runtime_error("JSON nested deeper than " + std::to_string(max_depth) +
                         " levels at line " + std::to_string(where.line) + ", column " +
                         std::to_string(where.column)),
      where_(where) {}

nlohmann::json parseJsonWithinDepth(std::string_view text, int max_depth) {
  if (const auto excess = findJsonDepthExcess(text, max_depth))
    throw JsonTooDeep(*excess, max_depth);
  return nlohmann::json::parse(text.begin(), text.end());
}

}  // namespace pitwall
