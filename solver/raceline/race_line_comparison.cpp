#include "solver/raceline/race_line_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "solver/raceline/periodic_lap.hpp"

namespace pitwall {

RaceLineComparison compareRaceLines(const LapProfile& a, const LapProfile& b, double track_length_m,
                                    const ComparisonGrid& grid) {
  if (!(track_length_m > 0.0) || !std::isfinite(track_length_m)) {
    throw std::invalid_argument("track length must be positive");
  }
  if (grid.samples < 2 || grid.samples > 20000) {
    throw std::invalid_argument("samples must be from 2 to 20000");
  }
  const std::vector<Sector> sectors =
      grid.sectors.empty() ? equalSectors(track_length_m, 10) : grid.sectors;
  const PeriodicLap lap_a(a, track_length_m, "A");
  const PeriodicLap lap_b(b, track_length_m, "B");

  RaceLineComparison c;
  c.lap_time_a_s = a.lap_time_s;
  c.lap_time_b_s = b.lap_time_s;
  c.delta_s = b.lap_time_s - a.lap_time_s;
  for (int k = 0; k < grid.samples; ++k) {
    const double s = track_length_m * k / (grid.samples - 1);
    c.s.push_back(s);
    c.vx_a.push_back(lap_a.vx(s));
    c.vx_b.push_back(lap_b.vx(s));
    c.delta_t.push_back(lap_b.time(s) - lap_a.time(s));
  }
  // The grid's ends are exact: the lap starts at 0 and ends with the whole lap times.
  c.delta_t.front() = 0.0;
  c.delta_t.back() = c.delta_s;

  for (const Sector& sector : sectors) {
    SectorDelta d;
    d.sector = sector;
    d.a = sectorTime(lap_a, sector);
    d.b = sectorTime(lap_b, sector);
    d.delta_s = d.b.time_s - d.a.time_s;
    c.sectors.push_back(d);
  }
  c.largest = c.sectors;
  std::stable_sort(c.largest.begin(), c.largest.end(),
                   [](const SectorDelta& x, const SectorDelta& y) {
                     return std::abs(x.delta_s) > std::abs(y.delta_s);
                   });
  c.largest.resize(std::min<std::size_t>(3, c.largest.size()));
  return c;
}

}  // namespace pitwall
