#pragma once

#include <string>
#include <string_view>

#include "solver/raceline/race_line.hpp"

namespace pitwall {

// Reads what `pitwall lto` exports (docs/sim.md):
//  - TUM traj_race_cl.csv: '#' comment lines, "# s_m; x_m; y_m; psi_rad; kappa_radpm; vx_mps;
//    ax_mps2", ';' or ',' separated, psi with 0 = north (converted to the atan2 convention here),
//    the last row repeating the first (dropped; its s is the loop length);
//  - JSON (`--format json`): summary plus a "points" array of objects with x, y, vx, s_line,
//    psi (atan2 convention), kappa and ax.
// JSON is chosen by a ".json" file name or content starting with '{'; anything else is read as
// TUM. s is shifted to start at 0. Throws RaceLineError naming the line or point.
RaceLine parseRaceLine(std::string_view content, std::string_view filename_hint);

// Reads the file and calls parseRaceLine. Throws RaceLineError when it cannot be read.
RaceLine loadRaceLineFile(const std::string& path);

}  // namespace pitwall
