#include "solver/track/delimited_text.hpp"

#include <cctype>
#include <cstdlib>

#include "solver/track/track_error.hpp"

namespace pitwall {
namespace {

std::string_view trim(std::string_view text) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v'; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

bool parseDouble(std::string_view field, double& value) {
  if (field.empty()) return false;
  // strtod needs a terminated string; fields are short, so the copy is cheap.
  const std::string text(field);
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

}  // namespace

std::vector<DelimitedLine> splitDelimitedLines(std::string_view content) {
  // A UTF-8 byte-order mark would otherwise end up in the first header field.
  if (content.substr(0, 3) == "\xEF\xBB\xBF") content.remove_prefix(3);
  std::vector<DelimitedLine> lines;
  int number = 0;
  std::size_t start = 0;
  while (start <= content.size()) {
    std::size_t end = content.find('\n', start);
    if (end == std::string_view::npos) end = content.size();
    ++number;
    std::string_view text = trim(content.substr(start, end - start));
    start = end + 1;
    if (text.empty()) continue;
    DelimitedLine line{number, false, {}};
    if (text.front() == '#') {
      line.is_comment = true;
      text = trim(text.substr(1));
    }
    const char separator = text.find(';') != std::string_view::npos ? ';' : ',';
    std::size_t field_start = 0;
    while (true) {
      const std::size_t field_end = text.find(separator, field_start);
      line.fields.push_back(trim(text.substr(field_start, field_end - field_start)));
      if (field_end == std::string_view::npos) break;
      field_start = field_end + 1;
    }
    // A trailing separator ("1,2,3,4,") leaves an empty last field that carries no data.
    if (line.fields.size() > 1 && line.fields.back().empty()) line.fields.pop_back();
    lines.push_back(std::move(line));
  }
  return lines;
}

double parseNumberField(const DelimitedLine& line, std::size_t column,
                        std::string_view column_name) {
  if (column >= line.fields.size()) {
    throw TrackError("parse_error",
                     "line " + std::to_string(line.number) + ": expected at least " +
                         std::to_string(column + 1) + " columns, found " +
                         std::to_string(line.fields.size()) + " (missing " +
                         std::string(column_name) + ")",
                     line.number);
  }
  double value = 0.0;
  if (!parseDouble(line.fields[column], value)) {
    throw TrackError("parse_error",
                     "line " + std::to_string(line.number) + ", column " +
                         std::to_string(column + 1) + " (" + std::string(column_name) +
                         "): " + quotedField(line.fields[column]) + " is not a number",
                     line.number);
  }
  return value;
}

bool isNumberField(std::string_view field) {
  double value = 0.0;
  return parseDouble(field, value);
}

std::string toLower(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower;
}

std::string quotedField(std::string_view field) {
  constexpr std::size_t kShown = 60;
  if (field.size() <= kShown) return "'" + std::string(field) + "'";
  return "'" + std::string(field.substr(0, kShown)) + "...' (" + std::to_string(field.size()) +
         " characters)";
}

}  // namespace pitwall
