#include "solver/track/cone_map.hpp"
#include "solver/track/delimited_text.hpp"
#include "solver/track/track_error.hpp"

namespace pitwall {

// FSDS/EUFS `tag,x,y,direction,...` and EPFL `cone_type,X,Y,Z,...` share the first three
// columns, so one reader serves both. The header row is optional (FSDS custom maps have none).
ConeMap parseConeCsv(std::string_view content) {
  ConeMap map;
  bool first_row = true;
  for (const DelimitedLine& line : splitDelimitedLines(content)) {
    if (line.is_comment) continue;
    const std::string tag = toLower(line.fields.front());
    if (first_row) {
      first_row = false;
      if (tag == "tag" || tag == "cone_type" || tag == "type") continue;
    }
    const Eigen::Vector2d position(parseNumberField(line, 1, "x"), parseNumberField(line, 2, "y"));
    if (tag == "blue") {
      map.left.push_back({position, line.number, static_cast<int>(map.left.size())});
    } else if (tag == "yellow") {
      map.right.push_back({position, line.number, static_cast<int>(map.right.size())});
    } else if (tag == "big_orange" || tag == "orange_big") {
      map.big_orange.push_back({position, line.number, static_cast<int>(map.big_orange.size())});
    } else if (tag == "car_start") {
      map.start_position = position;
    } else if (tag == "orange" || tag == "small_orange" || tag == "unknown") {
      // Small orange cones mark exit lanes and zones, not the driving boundaries.
    } else {
      throw TrackError("parse_error",
                       "line " + std::to_string(line.number) + ": unknown cone tag " +
                           quotedField(line.fields.front()) +
                           " (expected blue, yellow, big_orange, small_orange, orange, car_start)",
                       line.number);
    }
  }
  return map;
}

}  // namespace pitwall
