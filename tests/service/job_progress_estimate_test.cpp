// The progress bar of a job: an LTO's follows its convergence grid by grid and never moves
// back; a sim's is the distance driven over the distance of its laps.
#include "api/job_progress_estimate.hpp"

#include <gtest/gtest.h>

namespace pitwall::api {
namespace {

LtoProgress at(int grid, int solve_iteration, double error) {
  LtoProgress p;
  p.grid = grid;
  p.solve_iteration = solve_iteration;
  p.primal_infeasibility = error;
  p.dual_infeasibility = error;
  p.barrier_parameter = error;
  return p;
}

TEST(JobProgressEstimate, AnLtoBarMovesWithConvergenceWithinEachGridsShare) {
  LtoProgressBar bar(1e-6);
  // Grid 1 from an error of 1e2 to the tolerance: log-linear through its share [0, 0.6].
  EXPECT_DOUBLE_EQ(bar.update(at(1, 0, 1e2)), 0.0);
  EXPECT_NEAR(bar.update(at(1, 5, 1e-2)), 0.6 * 4.0 / 8.0, 1e-12);
  // A worse iterate (the barrier restarts) does not move the bar back.
  EXPECT_NEAR(bar.update(at(1, 6, 1e1)), 0.3, 1e-12);
  EXPECT_NEAR(bar.update(at(1, 9, 1e-6)), 0.6, 1e-12);
  // Grid 2 (the first refinement) has [0.6, 0.8], grid 3 [0.8, 0.9].
  EXPECT_NEAR(bar.update(at(2, 0, 1e-1)), 0.6, 1e-12);
  EXPECT_NEAR(bar.update(at(2, 3, 1e-6)), 0.8, 1e-12);
  EXPECT_NEAR(bar.update(at(3, 0, 1e-2)), 0.8, 1e-12);
  EXPECT_NEAR(bar.update(at(3, 4, 1e-4)), 0.85, 1e-12);
  // However many grids, it stays below 1 until the job has ended.
  for (int grid = 4; grid < 40; ++grid) EXPECT_LT(bar.update(at(grid, 9, 1e-9)), 1.0);
  EXPECT_DOUBLE_EQ(gridShareStart(0), 0.0);
  EXPECT_DOUBLE_EQ(gridShareStart(1), 0.0);
  EXPECT_DOUBLE_EQ(gridShareStart(2), 0.6);
}

TEST(JobProgressEstimate, ASimBarIsTheDistanceDriven) {
  EXPECT_DOUBLE_EQ(simProgressFraction(0, 0.0, 300.0, 2), 0.0);
  EXPECT_DOUBLE_EQ(simProgressFraction(0, 150.0, 300.0, 2), 0.25);
  EXPECT_DOUBLE_EQ(simProgressFraction(1, 150.0, 300.0, 2), 0.75);
  EXPECT_DOUBLE_EQ(simProgressFraction(2, 0.0, 300.0, 2), 0.99);  // 1 is the job's end
  EXPECT_DOUBLE_EQ(simProgressFraction(0, 10.0, 0.0, 2), 0.0);
}

}  // namespace
}  // namespace pitwall::api
