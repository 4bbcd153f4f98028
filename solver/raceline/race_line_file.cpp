#include "solver/raceline/race_line_file.hpp"

#include <cctype>
#include <fstream>
#include <sstream>

#include "solver/raceline/race_line_error.hpp"
#include "solver/raceline/race_line_formats.hpp"

namespace pitwall {
namespace {

bool endsWithJson(std::string_view name) {
  constexpr std::string_view kSuffix = ".json";
  if (name.size() < kSuffix.size()) return false;
  const std::string_view tail = name.substr(name.size() - kSuffix.size());
  for (std::size_t i = 0; i < kSuffix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(tail[i])) != kSuffix[i]) return false;
  }
  return true;
}

bool startsLikeJson(std::string_view content) {
  for (char c : content) {
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    return c == '{';
  }
  return false;
}

}  // namespace

RaceLine parseRaceLine(std::string_view content, std::string_view filename_hint) {
  // The content decides when it clearly is JSON, so a misnamed file still loads.
  if (startsLikeJson(content) || endsWithJson(filename_hint)) return parseJsonRaceLine(content);
  return parseTumRaceLine(content);
}

RaceLine loadRaceLineFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RaceLineError("cannot open race line file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw RaceLineError("cannot read race line file '" + path + "'");
  return parseRaceLine(text.str(), path);
}

}  // namespace pitwall
