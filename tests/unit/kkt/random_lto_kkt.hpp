#pragma once

// Random matrices with the LTO's KKT pattern (lto_kkt_layout.hpp), as Ipopt hands them to the
// MA27 bridge, and their dense copies: the block-chain and bordered solvers' tests check against
// Eigen's dense solve and eigenvalues of the same matrix.

#include <random>
#include <vector>

#include <Eigen/Dense>

#include "solver/kkt/lto_kkt_layout.hpp"
#include "tests/unit/qp/allocation_counter.hpp"

namespace pitwall::test {

// Triplets (1-based, either triangle, some entries split into duplicates) and the dense copy.
struct Kkt {
  std::vector<int> rows;
  std::vector<int> cols;
  std::vector<double> values;
  Eigen::MatrixXd dense;
};

// What to make hard about the random system.
struct Twist {
  double slack_scale = 1.0;    // scales every slack's Sigma (drawn in [0.1, 10])
  int copied_row = -1;         // this defect row of interval 1 becomes 0.3 x the one before
  bool flat_last_var = false;  // variable 0 of the last interval's points: no curvature at all
};

// Every block of the shape, its lap inequalities (s.lap_inequalities) included: each a row over
// every point's variables, with its slack and multiplier where Ipopt puts them.
Kkt randomLtoKkt(const LtoKktShape& s, double delta_c, std::mt19937& rng, Twist twist = {});

// A small shape: `intervals` of `points_per_interval` points, 4 variables and 2 inequalities a
// point, 3 defect rows per point.
LtoKktShape smallLtoShape(int intervals, int points_per_interval);

// The heap allocations of one factor() and one solve() of k's values by `solver` (a solver of
// solver/kkt/), which must factorise them.
template <class Solver>
long factorAndSolveAllocations(Solver& solver, const Kkt& k) {
  Eigen::VectorXd x = Eigen::VectorXd::Ones(k.dense.rows());
  long allocations = 0;
  bool factored = false;
  {
    AllocationWindow window;
    factored = solver.factor(k.values.data());
    solver.solve(x.data());
    allocations = window.count();
  }
  return factored ? allocations : -1;
}

}  // namespace pitwall::test
