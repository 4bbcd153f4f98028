#pragma once

#include <vector>

#include "solver/analysis/driven_log.hpp"
#include "solver/raceline/lap_profile.hpp"

namespace pitwall {

// One logged step within a lap.
struct LapSample {
  double s_m = 0.0;     // centre-line s from the start line, [0, length]
  double time_s = 0.0;  // since the lap started
  double vx = 0.0, vy = 0.0, r = 0.0, delta = 0.0, T = 0.0, n = 0.0;
  double ax = 0.0, ay = 0.0;  // body-frame accelerations [m/s^2]
  double solve_time_ms = 0.0;
  double x = 0.0, y = 0.0;
};

struct DrivenLap {
  int number = 0;             // 1, 2, ... as the simulator counts timed laps
  double start_time_s = 0.0;  // on the log's clock: when the car crossed the line
  // The lap's time for a complete lap; for the unfinished last one, the time it has run.
  double lap_time_s = 0.0;
  bool complete = false;
  std::vector<LapSample> samples;

  // A complete lap on the centre-line s (LapProfile's rules: s and time strictly increasing
  // inside (0, length)); std::invalid_argument for an unfinished lap.
  LapProfile profile(double length_m) const;
};

// The laps of a log as the simulator times them (solver/sim/lap_timer.hpp): on the unwrapped
// progress, a lap ends when s passes the next multiple of the track length; a run that starts
// within 1 m of the line times lap 1 from its first row, any other first drives to the line
// (the out-lap is not a lap). A last lap that did not finish is returned with complete = false.
// Every row gets the body-frame accelerations of the logged velocities, a_x = dv_x/dt - v_y r
// and a_y = dv_y/dt + v_x r, by central differences in time.
std::vector<DrivenLap> splitDrivenLaps(const DrivenLog& log, double length_m);

}  // namespace pitwall
