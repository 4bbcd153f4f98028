#pragma once

#include "solver/raceline/periodic_profile.hpp"
#include "solver/raceline/race_line.hpp"
#include "solver/track/track.hpp"

namespace pitwall {

// The path MPC-Curv follows (paper §III-B) and the speed profile V̄x(s) that bounds its terminal
// speed, both on the path's own arc length s.
class ReferencePath {
 public:
  enum class Kind { RaceLine, Centerline };

  // The race line as the path: its own curvature, and the track edges re-expressed relative to
  // it (w_left = N_L(s_c) - n_c, w_right = N_R(s_c) + n_c at the centre-line projection
  // (s_c, n_c) of each point). Smoothed only below two point spacings, so the line keeps its
  // shape. Where the inner width reaches the line's corner radius it is clipped to
  // 0.95/|kappa| (a race line on the outside of a bend has lots of room inside, which the
  // curvilinear frame cannot represent) instead of rejected. Throws RaceLineError when a point
  // lies off the track or the path cannot be built.
  static ReferencePath fromRaceLine(const RaceLine& line, const Track& track);

  // The track's centre line as the path, with the race line's speeds mapped onto it by
  // projecting the race-line points onto the centre line.
  static ReferencePath fromCenterline(const Track& track, const RaceLine& speed_source);

  const Track& path() const { return path_; }
  // V̄x(s) [m/s]: periodic, linear interpolation, O(1), no allocation; any real s.
  double speedLimit(double s) const { return speed_(s); }
  // Heading of the path minus that of the track's centre line at the same place [rad]: a car
  // at heading mu to the path sits at mu + offset to the track edges (zero on the centre line).
  // Same lookup cost as speedLimit.
  double edgeHeadingOffset(double s) const { return edge_heading_(s); }
  double length() const { return path_.length(); }
  Kind kind() const { return kind_; }

 private:
  ReferencePath(Track path, PeriodicProfile speed, PeriodicProfile edge_heading, Kind kind);

  Track path_;
  PeriodicProfile speed_;
  PeriodicProfile edge_heading_;
  Kind kind_;
};

const char* toString(ReferencePath::Kind kind);  // "raceline" | "centerline"

}  // namespace pitwall
