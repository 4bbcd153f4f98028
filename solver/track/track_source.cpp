#include "solver/track/track_source.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "solver/track/cone_centerline.hpp"
#include "solver/track/delimited_text.hpp"
#include "solver/track/format_parsers.hpp"
#include "solver/track/track_error.hpp"

namespace pitwall {
namespace {

bool endsWith(std::string_view text, std::string_view suffix) {
  return text.size() >= suffix.size() &&
         toLower(text.substr(text.size() - suffix.size())) == suffix;
}

bool isConeTag(const std::string& tag) {
  return tag == "blue" || tag == "yellow" || tag == "big_orange" || tag == "small_orange" ||
         tag == "orange" || tag == "car_start" || tag == "tag" || tag == "cone_type";
}

TrackFormat detectFormat(std::string_view content, std::string_view filename_hint) {
  std::size_t first = content.find_first_not_of(" \t\r\n");
  if (content.substr(0, 3) == "\xEF\xBB\xBF") first = content.find_first_not_of(" \t\r\n", 3);
  if (first == std::string_view::npos) throw TrackError("unknown_format", "the file is empty");
  if (content[first] == '{') {
    if (content.find("\"X_i\"") != std::string_view::npos) return TrackFormat::MpccJson;
    return TrackFormat::PitwallJson;
  }
  if (content.find("cones_left") != std::string_view::npos ||
      content.find("cones_right") != std::string_view::npos || endsWith(filename_hint, ".yaml") ||
      endsWith(filename_hint, ".yml")) {
    return TrackFormat::FssimYaml;
  }
  for (const DelimitedLine& line : splitDelimitedLines(content)) {
    const std::string head = toLower(line.fields.front());
    if (line.is_comment) {
      if (head == "x_m") return TrackFormat::TumCsv;
      if (head == "x") return TrackFormat::EpflCsv;
      continue;
    }
    if (isConeTag(head)) return TrackFormat::ConeCsv;
    if (head == "x_m") return TrackFormat::TumCsv;
    if (head == "x") return TrackFormat::EpflCsv;
    if (isNumberField(line.fields.front())) {
      if (line.fields.size() >= 4) return TrackFormat::TumCsv;
      throw TrackError("unknown_format",
                       "line " + std::to_string(line.number) + " has " +
                           std::to_string(line.fields.size()) +
                           " columns; a centre line needs x, y, right width, left width",
                       line.number);
    }
    throw TrackError("unknown_format",
                     "line " + std::to_string(line.number) + ": cannot tell the format from " +
                         quotedField(line.fields.front()) +
                         " (expected a TUM/EPFL centre-line CSV, a cone CSV, fssim YAML or JSON)",
                     line.number);
  }
  throw TrackError("unknown_format", "the file holds only comments");
}

}  // namespace

std::string toString(TrackFormat format) {
  switch (format) {
    case TrackFormat::TumCsv:
      return "tum_csv";
    case TrackFormat::EpflCsv:
      return "epfl_csv";
    case TrackFormat::FssimYaml:
      return "fssim_yaml";
    case TrackFormat::ConeCsv:
      return "cone_csv";
    case TrackFormat::MpccJson:
      return "mpcc_json";
    case TrackFormat::PitwallJson:
      return "pitwall_json";
  }
  return "unknown";
}

TrackSource parseTrack(std::string_view content, std::string_view filename_hint) {
  const TrackFormat format = detectFormat(content, filename_hint);
  TrackSource source{format, {}, {}, false, 0.0};
  switch (format) {
    case TrackFormat::TumCsv:
    case TrackFormat::EpflCsv:
      source = parseCenterlineCsv(content, format);
      break;
    case TrackFormat::MpccJson:
      source = parseMpccJson(content);
      break;
    case TrackFormat::PitwallJson:
      source = parsePitwallJson(content);
      break;
    case TrackFormat::FssimYaml:
      source = centerlineFromCones(parseFssimYaml(std::string(content)), format);
      break;
    case TrackFormat::ConeCsv:
      source = centerlineFromCones(parseConeCsv(content), format);
      break;
  }
  // Explicitly closed files repeat the first point at the end; the loop is implicit for us.
  auto& points = source.points;
  if (points.size() > 1 &&
      std::hypot(points.back().x - points.front().x, points.back().y - points.front().y) <= 1e-6) {
    points.pop_back();
    if (source.source_lines.size() > points.size()) source.source_lines.pop_back();
  }
  return source;
}

TrackSource loadTrackFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw TrackError("parse_error", "cannot open track file '" + path + "'");
  std::ostringstream content;
  content << file.rdbuf();
  try {
    return parseTrack(content.str(), path);
  } catch (const TrackError& e) {
    throw TrackError(e.code(), path + ": " + std::string(e.what()).substr(e.code().size() + 2),
                     e.line(), e.index());
  }
}

}  // namespace pitwall
