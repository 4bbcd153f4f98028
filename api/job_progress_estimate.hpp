#pragma once

#include "solver/lto/lto_options.hpp"

namespace pitwall::api {

// The fraction of an LTO's work done, for the progress bar (events' "progress", GET /v1/jobs'
// "progress"). Ipopt cannot say how many iterations it will need, so the bar follows what it
// can measure: each grid takes a share of the bar, the grid asked for 0.6 and every refinement
// round half of what is left (0.2, 0.1, ...; the coarse start shares the first grid's), and
// within its share a grid moves with its convergence: the NLP error max(inf_pr, inf_du, mu) on a
// log scale from the grid's first iterate down to the tolerance. It never moves back, and it
// stays below 1 until the job has ended.
class LtoProgressBar {
 public:
  explicit LtoProgressBar(double tolerance);
  double update(const LtoProgress& p);

 private:
  double tolerance_;
  int grid_ = -1;
  double start_error_ = 1.0;
  double fraction_ = 0.0;
};

// The share of the bar before grid `grid` starts (grid 0 and 1: 0).
double gridShareStart(int grid);

// A sim's fraction: the distance driven over the distance of its laps, so a car that is slow
// on one lap moves the bar slowly there.
double simProgressFraction(int laps_completed, double s_in_lap_m, double track_length_m, int laps);

}  // namespace pitwall::api
