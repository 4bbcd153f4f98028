#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace pitwall {

// One non-blank line of a comma- or semicolon-separated text file.
struct DelimitedLine {
  int number;                            // 1-based line number in the file
  bool is_comment;                       // the line started with '#'
  std::vector<std::string_view> fields;  // trimmed fields, the leading '#' removed
};

// Splits text into lines (LF or CRLF), drops blank lines, splits each line at ',' or ';' and
// trims spaces and tabs. The views point into `content`, which must outlive the result.
std::vector<DelimitedLine> splitDelimitedLines(std::string_view content);

// Parses a whole field as a number ("nan"/"inf" are accepted here so that the validation can
// report them as not finite). Throws TrackError "parse_error" naming the line and column.
double parseNumberField(const DelimitedLine& line, std::size_t column,
                        std::string_view column_name);

// True when the field parses completely as a number.
bool isNumberField(std::string_view field);

std::string toLower(std::string_view text);

// A field of the file as an error message quotes it: at most 60 characters, then "...", so the
// message of a bad 16 MB line is not 16 MB (it travels back from the parser process, which
// reads at most 8 MiB).
std::string quotedField(std::string_view field);

}  // namespace pitwall
