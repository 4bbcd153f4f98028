#pragma once

// What the outside plant takes from the race line the controller follows: where and how fast a
// flying start begins, the start/finish line the laps are timed on (through the line's first
// point, across its direction), and the LTO's lap time to compare against. Read from the TUM
// `traj_race_cl.csv` file itself (no solver/ code); the heading comes from the points, so the
// file's psi convention plays no part.

#include <string>
#include <vector>

#include "tests/car/outside_plant/track_edges.hpp"

namespace outside {

struct RaceLineStart {
  Point position;
  double heading = 0.0;  // atan2 convention, from the first two points [rad]
  double speed = 0.0;    // vx of the first row [m/s]
  double curvature = 0.0;
  double length = 0.0;     // closed polyline length [m]
  double lto_lap_s = 0.0;  // from the "lap time X s" comment, 0 if there is none
  std::vector<Point> points;  // the closed line (the repeated first row dropped)

  // The distance from p to the closed polyline [m].
  double distanceTo(const Point& p) const;
};

// Throws naming the file and line.
RaceLineStart readRaceLineStart(const std::string& path);

}  // namespace outside
