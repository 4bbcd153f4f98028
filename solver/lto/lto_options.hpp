#pragma once

#include <functional>
#include <optional>
#include <string>

#include "solver/lto/lto_scheme.hpp"
#include "solver/vehicle/model_kind.hpp"

namespace pitwall {

// Forward Euler in s is unstable for the lateral/yaw dynamics once a step lasts longer than
// about 2/lambda (lambda ~ C_alpha/(m v_x), ~9/s for the FS car at 30 m/s): keep Delta s <= 1 m.
constexpr double kMaxEulerNodeSpacing = 1.0;

// The linear solver inside Ipopt. BlockChain knows the LTO's KKT structure (solver/kkt/) and
// falls back to MUMPS for any Ipopt run whose system it cannot take; MUMPS is Ipopt's general
// sparse solver, kept to compare against.
enum class LtoLinearSolver { BlockChain, Mumps };

// "block-chain" | "mumps"; throws std::invalid_argument naming the choices.
LtoLinearSolver parseLtoLinearSolver(const std::string& name);
const char* toString(LtoLinearSolver solver);

struct LtoOptions {
  // The equations of the car (docs/vehicle.md "Models"): Car, the vehicle file's whole car
  // without the actuators' lags (a lap's time scale does not resolve 20-30 ms; their rate limits
  // stay), or Paper, the paper's model. The library default is the paper's; `pitwall lto` and LTO
  // jobs default to kDefaultModel, Car (model_kind.hpp).
  ModelKind model = ModelKind::Paper;
  LtoScheme scheme = LtoScheme::HermiteSimpson;
  LtoLinearSolver linear_solver = LtoLinearSolver::BlockChain;
  // The paper's N: the loop has N + 1 nodes k = 0..N, (N + 1) Delta s = track length.
  int nodes = 1000;
  // Upper bound on v_x [m/s], tighter than the vehicle's own (the paper used 17 m/s for safety).
  std::optional<double> vx_max;
  // The accumulator energy one lap may take [kWh] (docs/lto.md "Power and energy"): an integral
  // constraint over the lap of the drive power over the drivetrain efficiency, less what braking
  // regenerates. None: no budget. A budget below what the track's losses alone take at the
  // vehicle's minimum speed is refused before the solve (std::invalid_argument).
  std::optional<double> energy_per_lap_kwh;
  // Halve the intervals where the exported line is not consistent with the model (path
  // acceleration vs the model's) and solve again, up to max_refinements times. Euler: never.
  bool refine = true;
  int max_refinements = 4;
  // Refinement stops before a grid of more intervals than this: a solve's memory grows with
  // them (solver/lto/lto_memory.hpp), and a worker sets it from its budget.
  int max_intervals = 40000;
  int max_iterations = 1000;
  double tolerance = 1e-6;  // Ipopt tol (scaled NLP error)
  // Ipopt 3.11 has max_cpu_time only (no wall-time limit). The service also kills the worker.
  double max_cpu_time_s = 600.0;
  int print_level = 0;  // Ipopt's own console output, 0 = silent
  // The lap-time value of each vehicle parameter at the solution (LtoResult::sensitivities):
  // on by default, it costs a few percent of the solve (docs/lto.md "Sensitivities"). Off for
  // the re-solves that check them.
  bool sensitivities = true;
};

// One Ipopt iteration, as reported by its intermediate callback, and where the solve is.
struct LtoProgress {
  // Ipopt iterations so far over every solve of this LTO, as LtoResult::iterations counts them:
  // a solve's starting point (its iterate 0) has the number its predecessor ended with.
  int iteration = 0;
  // The objective: the lap time plus the regularisation of the input rates and of the slip
  // angle (LtoWeights), so a little above the lap time the solve reports.
  double objective = 0.0;
  double primal_infeasibility = 0.0;
  double dual_infeasibility = 0.0;
  double barrier_parameter = 0.0;
  int solve_iteration = 0;  // within the current Ipopt solve, 0 = its starting point
  // The grid being solved: 1 is the grid asked for, each refinement round adds one, at most
  // max_grids; 0 is the coarser grid a hard start is solved on first. grid_nodes is its N.
  int grid = 1;
  int max_grids = 1;
  int grid_nodes = 0;
  // "start" (the first solve of a grid), "retry" (the same grid from another initial guess,
  // after a solve that did not converge), "coarse" (grid 0), "fallback" (the same solve with
  // MUMPS after the block-chain solver refused the system), "energy" (the energy budget's
  // smoothing narrowed, warm from the solve before; docs/lto.md "Power and energy").
  const char* stage = "start";
};

// Called once per iteration; return false to cancel the solve.
using LtoProgressCallback = std::function<bool(const LtoProgress&)>;

}  // namespace pitwall
