#include "api/job_progress_estimate.hpp"

#include <algorithm>
#include <cmath>

namespace pitwall::api {

namespace {

constexpr double kFirstGridShare = 0.6;
constexpr double kLastFraction = 0.99;  // 1 is the job's end, written with its outcome

double nlpError(const LtoProgress& p) {
  return std::max({p.primal_infeasibility, p.dual_infeasibility, p.barrier_parameter, 1e-300});
}

}  // namespace

double gridShareStart(int grid) {
  if (grid <= 1) return 0.0;
  // 0.6, then half of what is left for every further grid: 1 - 0.4 * 0.5^(grid - 2).
  return 1.0 - (1.0 - kFirstGridShare) * std::pow(0.5, grid - 2);
}

LtoProgressBar::LtoProgressBar(double tolerance) : tolerance_(std::max(tolerance, 1e-300)) {}

double LtoProgressBar::update(const LtoProgress& p) {
  const int grid = std::max(1, p.grid);
  const double error = nlpError(p);
  if (grid != grid_ || p.solve_iteration == 0) {
    // A new grid, or a new solve of one (another start): measured from its own first iterate.
    if (grid != grid_ || error > start_error_) start_error_ = std::max(error, tolerance_ * 10.0);
    grid_ = grid;
  }
  const double span = std::log(start_error_ / tolerance_);
  const double done =
      std::clamp(std::log(start_error_ / std::max(error, tolerance_)) / span, 0.0, 1.0);
  const double begin = gridShareStart(grid);
  const double end = gridShareStart(grid + 1);
  fraction_ = std::max(fraction_, std::min(kLastFraction, begin + done * (end - begin)));
  return fraction_;
}

double simProgressFraction(int laps_completed, double s_in_lap_m, double track_length_m, int laps) {
  if (laps < 1 || !(track_length_m > 0.0)) return 0.0;
  const double driven = laps_completed + std::clamp(s_in_lap_m / track_length_m, 0.0, 1.0);
  return std::clamp(driven / laps, 0.0, kLastFraction);
}

}  // namespace pitwall::api
