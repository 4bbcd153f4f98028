#include "solver/raceline/reference_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "solver/raceline/race_line_error.hpp"
#include "solver/track/periodic_coordinate.hpp"
#include "solver/track/track_error.hpp"

namespace pitwall {
namespace {

// Windowed projection: a global search could snap to a neighbouring part of the circuit where
// two straights run side by side; following the line keeps each point on its own stretch.
constexpr double kMinProjectionWindow = 10.0;  // [m]

std::vector<Track::Frenet> projectAlong(const RaceLine& line, const Track& track,
                                        double line_to_track_scale) {
  std::vector<Track::Frenet> result;
  result.reserve(line.size());
  for (std::size_t i = 0; i < line.size(); ++i) {
    const Eigen::Vector2d p(line.x[i], line.y[i]);
    if (i == 0) {
      result.push_back(track.project(p));
      continue;
    }
    const double ds = (line.s[i] - line.s[i - 1]) * line_to_track_scale;
    const double window = std::max(kMinProjectionWindow, 5.0 * ds);
    result.push_back(track.project(p, result.back().s + ds, window));
  }
  return result;
}

double medianSpacing(const RaceLine& line) {
  std::vector<double> ds(line.size());
  for (std::size_t i = 0; i + 1 < line.size(); ++i) ds[i] = line.s[i + 1] - line.s[i];
  ds.back() = line.length_m - line.s.back();
  std::nth_element(ds.begin(), ds.begin() + static_cast<long>(ds.size() / 2), ds.end());
  return ds[ds.size() / 2];
}

PeriodicProfile speedOn(const Track& path, const std::vector<Track::Frenet>& frenet,
                        const RaceLine& line) {
  std::vector<double> s(frenet.size());
  for (std::size_t i = 0; i < frenet.size(); ++i) s[i] = frenet[i].s;
  return PeriodicProfile(s, line.vx, path.length(), path.nodeSpacing());
}

}  // namespace

ReferencePath::ReferencePath(Track path, PeriodicProfile speed, PeriodicProfile edge_heading,
                             Kind kind)
    : path_(std::move(path)),
      speed_(std::move(speed)),
      edge_heading_(std::move(edge_heading)),
      kind_(kind) {}

ReferencePath ReferencePath::fromRaceLine(const RaceLine& line, const Track& track) {
  validateRaceLine(line);
  const std::vector<Track::Frenet> on_track =
      projectAlong(line, track, track.length() / line.length_m);
  std::vector<CenterlinePoint> points;
  points.reserve(line.size());
  for (std::size_t i = 0; i < line.size(); ++i) {
    const Track::Frenet& f = on_track[i];
    const double w_left = track.widthLeft(f.s) - f.n;
    const double w_right = track.widthRight(f.s) + f.n;
    if (!(w_left > 0.0) || !(w_right > 0.0)) {
      throw RaceLineError("race line point " + std::to_string(i) + " at (" +
                              std::to_string(line.x[i]) + ", " + std::to_string(line.y[i]) +
                              ") lies outside the track (" + std::to_string(f.n) +
                              " m from the centre line at s = " + std::to_string(f.s) + " m)",
                          std::nullopt, static_cast<int>(i));
    }
    points.push_back({line.x[i], line.y[i], w_right, w_left});
  }
  TrackOptions options;
  options.smoothing_wavelength_m = 2.0 * medianSpacing(line);
  options.max_normal_overlap = std::numeric_limits<double>::infinity();
  try {
    Track path = Track::fromCenterline(points, options);
    const std::vector<Track::Frenet> on_path =
        projectAlong(line, path, path.length() / line.length_m);
    PeriodicProfile speed = speedOn(path, on_path, line);
    std::vector<double> s(on_path.size());
    std::vector<double> offset(on_path.size());
    for (std::size_t i = 0; i < on_path.size(); ++i) {
      s[i] = on_path[i].s;
      const double d = path.heading(on_path[i].s) - track.heading(on_track[i].s);
      offset[i] = wrapAngle(d);
    }
    PeriodicProfile edge_heading(s, offset, path.length(), path.nodeSpacing());
    return ReferencePath(std::move(path), std::move(speed), std::move(edge_heading),
                         Kind::RaceLine);
  } catch (const TrackError& e) {
    throw RaceLineError(std::string("cannot build a reference path from the race line: ") +
                        e.what());
  }
}

ReferencePath ReferencePath::fromCenterline(const Track& track, const RaceLine& speed_source) {
  validateRaceLine(speed_source);
  const std::vector<Track::Frenet> on_track =
      projectAlong(speed_source, track, track.length() / speed_source.length_m);
  PeriodicProfile speed = speedOn(track, on_track, speed_source);
  PeriodicProfile no_offset({0.0}, {0.0}, track.length(), track.length());
  return ReferencePath(track, std::move(speed), std::move(no_offset), Kind::Centerline);
}

const char* toString(ReferencePath::Kind kind) {
  return kind == ReferencePath::Kind::RaceLine ? "raceline" : "centerline";
}

}  // namespace pitwall
