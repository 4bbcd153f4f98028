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

}  // namespace pitwall
