#pragma once

#include <vector>

namespace pitwall {

// One race line's lap as a function of the track's centre-line arc length s (the LTO's own
// independent variable), so two lines of the same track share the coordinate even though the
// lines themselves have different lengths.
struct LapProfile {
  std::vector<double> s;     // centre-line arc length, strictly increasing, within [0, length]
  std::vector<double> time;  // time since the start line at s [s], strictly increasing
  std::vector<double> vx;    // longitudinal speed at s [m/s]
  double lap_time_s = 0.0;   // time of the whole loop, start line to start line
};

// How A and B differ over one of the equal-length sectors of the centre line.
struct SectorDelta {
  int index = 0;  // 0 = the sector starting at the start line
  double s_start_m = 0.0;
  double s_end_m = 0.0;
  double time_a_s = 0.0;  // time A spends in the sector
  double time_b_s = 0.0;
  double delta_s = 0.0;  // time_b_s - time_a_s: > 0 where B loses time to A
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
  int sectors = 10;   // equal-length sectors, 1 to 1000
};

// Interpolates both laps (linearly, periodically across the start line) on a common s grid and
// splits the centre line into equal-length sectors. Throws std::invalid_argument naming the
// line ("line A"/"line B") and the point at fault when a profile is not a lap of this track.
RaceLineComparison compareRaceLines(const LapProfile& a, const LapProfile& b, double track_length_m,
                                    const ComparisonGrid& grid = {});

}  // namespace pitwall
