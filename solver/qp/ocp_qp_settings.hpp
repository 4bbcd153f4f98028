#pragma once

namespace pitwall {

struct OcpQpSettings {
  int max_iterations = 50;
  double tol_stationarity = 1e-8;
  double tol_equality = 1e-8;
  double tol_inequality = 1e-8;
  double tol_complementarity = 1e-8;
  // Added to the Hessian diagonals inside the Riccati recursion only (the residuals stay exact),
  // so a merely semidefinite cost still factorizes; the iteration corrects the tiny bias.
  double regularization = 1e-12;
  // Fraction of the step to the boundary of t, lam >= 0 (Mehrotra's tau).
  double step_fraction = 0.995;
  // Separate step lengths for the primal (x, u, t, soft slacks) and the dual (pi, lam)
  // variables, each to its own boundary (HPIPM's split_step), instead of the shorter of the two
  // for both. A warm-started QP, whose multipliers come from the previous plan, otherwise spends
  // its first iterations on steps of a few percent that one multiplier heading for zero holds
  // back. Near the solution both are 1 and the iteration is the same.
  bool split_step = false;
  // A step shorter than this means the iteration is stuck: reported as NumericalFailure.
  double min_step = 1e-12;
  // Cold start: interior-point slacks are at least initial_slack, multipliers initial_mu / slack.
  double initial_slack = 1.0;
  double initial_mu = 1.0;
  // Warm start from the solver's stored primal solution (the previous one, optionally advanced by
  // shiftSolution()). Slacks and multipliers are re-initialized with the warm_* values.
  bool warm_start = false;
  double warm_slack = 1e-2;
  double warm_mu = 1e-1;
  // With warm_start, also start each multiplier from the stored one (advanced by
  // shiftSolution() like the primal), raised to at least warm_mu / slack: a side that was active
  // keeps its multiplier instead of restarting at the centring value.
  bool warm_start_duals = false;
};

}  // namespace pitwall
