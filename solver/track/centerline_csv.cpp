#include "solver/track/delimited_text.hpp"
#include "solver/track/format_parsers.hpp"
#include "solver/track/track_error.hpp"

namespace pitwall {

TrackSource parseCenterlineCsv(std::string_view content, TrackFormat format) {
  static constexpr std::string_view kColumns[] = {"x", "y", "right width", "left width"};
  TrackSource source{format, {}, {}, false, 0.0};
  bool header_seen = false;
  for (const DelimitedLine& line : splitDelimitedLines(content)) {
    if (line.is_comment) continue;
    // A header without '#' (EPFL fsds_* files) is a non-numeric first row.
    if (!header_seen && source.points.empty() && !isNumberField(line.fields.front())) {
      header_seen = true;
      continue;
    }
    CenterlinePoint point{};
    point.x = parseNumberField(line, 0, kColumns[0]);
    point.y = parseNumberField(line, 1, kColumns[1]);
    point.w_right = parseNumberField(line, 2, kColumns[2]);
    point.w_left = parseNumberField(line, 3, kColumns[3]);
    source.points.push_back(point);
    source.source_lines.push_back(line.number);
  }
  return source;
}

}  // namespace pitwall
