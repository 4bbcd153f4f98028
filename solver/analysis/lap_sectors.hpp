#pragma once

#include <string>
#include <vector>

#include "solver/raceline/periodic_lap.hpp"

namespace pitwall {

// The sectors of a lap as a race engineer names them: pieces of the track's centre line
// [s_start, s_end] that tile [0, length], numbered 1, 2, ... in driving order from the start
// line, the one numbering the API, the CLI and the page all show.
enum class SectorKind {
  Corner,    // from the braking point before the corner to its exit
  Straight,  // from a corner's exit to the next braking point
  User,      // between s values the user gave
  Equal,     // one of K equal-length pieces
};
const char* toString(SectorKind kind);

struct Sector {
  int number = 0;  // 1, 2, ... from the start line
  SectorKind kind = SectorKind::Equal;
  // "T3" (the third corner), "T3-T4" (the straight between), "start-T1" and "T9-finish" (the
  // straights at the line), "S2" (user and equal sectors).
  std::string name;
  int corner = 0;  // the corner's number for a Corner, else 0
  double s_start_m = 0.0;
  double s_end_m = 0.0;
};

// The curvature of the track's centre line along its s (the stored plotting geometry).
struct CurvatureProfile {
  std::vector<double> s;
  std::vector<double> kappa;
};

struct CornerDetection {
  // |kappa| at and above which the car cannot stay at the reference lap's top speed:
  // lateral_grip / v_top^2.
  double curvature_threshold_per_m = 0.0;
  double top_speed_mps = 0.0;
  std::vector<Sector> sectors;
};

// Corners found from the centre line's curvature: every stretch where |kappa| is at or above the
// threshold is a corner's core (two of one direction with no braking between them are one
// corner with two apexes; a change of direction is a new corner). Each corner runs from the
// braking point, the last point at the reference lap's highest speed since the previous
// corner's exit, to its exit, where the curvature falls below the threshold again (or the next
// braking point, whichever comes first, or when less than 5 m of straight would be left); a
// stretch the reference drives without slowing by 0.5 m/s is no corner; the rest are
// straights. A track with no corner is one straight sector, "lap". Corners are numbered T1, T2, ...
// by where they are slowest. `lateral_grip_mps2` is the car's lateral limit at the top speed
// (friction_envelope.hpp). Throws std::invalid_argument for a profile that does not cover the
// track.
CornerDetection cornerSectors(const CurvatureProfile& track, double length_m,
                              const PeriodicLap& reference, double lateral_grip_mps2);

// K equal-length sectors S1..SK (1 <= K <= 1000).
std::vector<Sector> equalSectors(double length_m, int count);

// Sectors between the given s values (where sectors 2, 3, ... start): strictly increasing,
// inside (0, length), at most 999; std::invalid_argument naming the value otherwise.
std::vector<Sector> userSectors(double length_m, const std::vector<double>& starts_m);

// One lap through one sector: the time it spends there and its speeds at the entry, at its
// slowest point (the apex of a corner) and at the exit.
struct SectorTime {
  double time_s = 0.0;
  double v_entry_mps = 0.0;
  double v_min_mps = 0.0;
  double s_min_m = 0.0;  // where it is slowest
  double v_exit_mps = 0.0;
};
SectorTime sectorTime(const PeriodicLap& lap, const Sector& sector);

}  // namespace pitwall
