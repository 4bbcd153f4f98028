#pragma once

#include <vector>

#include "solver/analysis/lap_sectors.hpp"
#include "solver/raceline/lap_profile.hpp"

namespace pitwall {

// How laps A and B differ over one sector.
struct SectorDelta {
  Sector sector;
  SectorTime a;  // A's time and speeds in the sector
  SectorTime b;
  double delta_s = 0.0;  // b.time_s - a.time_s: > 0 where B loses time to A
};

struct RaceLineComparison {
  double lap_time_a_s = 0.0;
  double lap_time_b_s = 0.0;
  double delta_s = 0.0;      // lap_time_b_s - lap_time_a_s
  std::vector<double> s;     // the common grid: `samples` points from 0 to the track length
  std::vector<double> vx_a;  // speeds on the grid [m/s]
  std::vector<double> vx_b;
  std::vector<double> delta_t;       // t_b(s) - t_a(s), 0 at the start line, delta_s at the end
  std::vector<SectorDelta> sectors;  // all of them, in driving order
  std::vector<SectorDelta>
      largest;  // the three (or fewer) with the largest |delta_s|, largest first
};

struct ComparisonGrid {
  int samples = 500;  // grid points, 2 to 20000
  // The sectors (lap_sectors.hpp), tiling [0, length]; none: ten equal-length ones.
  std::vector<Sector> sectors;
};

// Interpolates both laps (linearly, periodically across the start line) on a common s grid and
// times both through every sector. Throws std::invalid_argument naming the line ("line A" /
// "line B") and the point at fault when a profile is not a lap of this track.
RaceLineComparison compareRaceLines(const LapProfile& a, const LapProfile& b, double track_length_m,
                                    const ComparisonGrid& grid = {});

}  // namespace pitwall
