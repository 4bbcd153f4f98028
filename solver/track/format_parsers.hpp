#pragma once

#include <string_view>

#include "solver/track/track_source.hpp"

// Parsers of the individual formats; parseTrack (track_source.cpp) picks one of them.
namespace pitwall {

// TUM and EPFL centre-line CSV: x, y, right width, left width per row.
TrackSource parseCenterlineCsv(std::string_view content, TrackFormat format);
// alexliniger/MPCC JSON: X/Y centre line, X_i/Y_i inner and X_o/Y_o outer boundary.
TrackSource parseMpccJson(std::string_view content);
// Our own JSON: {"x": [...], "y": [...], "w_right": [...], "w_left": [...]}.
TrackSource parsePitwallJson(std::string_view content);

}  // namespace pitwall
