#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace pitwall {

// One sample of a centre line: position and the distances to the right and left track edges,
// measured perpendicular to the line, all in metres.
struct CenterlinePoint {
  double x;
  double y;
  double w_right;
  double w_left;
};

enum class TrackFormat { TumCsv, EpflCsv, FssimYaml, ConeCsv, MpccJson, PitwallJson };

// "tum_csv", "epfl_csv", "fssim_yaml", "cone_csv", "mpcc_json", "pitwall_json".
std::string toString(TrackFormat format);

// A track as read from a file, before smoothing: centre-line points in driving order, the loop
// closed implicitly (the last point does not repeat the first).
struct TrackSource {
  TrackFormat format;
  std::vector<CenterlinePoint> points;
  // 1-based file line of each point, when the format has one line per point; else empty.
  std::vector<int> source_lines;
  // True when the centre line was reconstructed from a cone map.
  bool from_cones = false;
  // Suggested smoothing cut-off wavelength [m] for Track (0 = let Track decide). Cone-derived
  // lines carry the kinks of the cone spacing, so they ask for a cut-off above that spacing.
  double smoothing_wavelength_hint_m = 0.0;
};

// Reads a file and calls parseTrack with its content and name. Throws TrackError.
TrackSource loadTrackFile(const std::string& path);

// Detects the format from the content (the file name's extension is only a hint) and parses it.
// Throws TrackError ("unknown_format", "parse_error", "cones_unpaired", "not_closed", ...).
TrackSource parseTrack(std::string_view content, std::string_view filename_hint);

}  // namespace pitwall
