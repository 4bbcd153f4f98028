#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "solver/lto/lto_options.hpp"
#include "solver/lto/lto_scheme.hpp"
#include "solver/lto/lto_sensitivities.hpp"
#include "solver/vehicle/corridor.hpp"

namespace pitwall {

enum class LtoStatus {
  Solved,          // Ipopt converged (to tol, or to its acceptable level); all checks passed
  Infeasible,      // Ipopt found the problem (locally) infeasible: track too tight for the car
  IterationLimit,  // max_iterations reached
  TimeLimit,       // max_cpu_time reached
  Cancelled,       // the progress callback asked to stop
  Failed,          // any other Ipopt failure, or a result that failed our checks
};

const char* toString(LtoStatus status);

// One exported point of the race line: a collocation point or a sample of the scheme's own
// interpolant between them (lto/race_line_sampling.hpp). s, n, mu refer to the track's centre
// line (the LTO's reference path); x, y, psi, kappa describe the driven line itself and follow
// from the states, not from differences of neighbouring points.
struct RaceLinePoint {
  double s = 0.0;              // centre-line arc length of the node [m]
  double n = 0.0;              // lateral offset, positive left [m]
  double mu = 0.0;             // heading relative to the centre line [rad]
  double vx = 0.0;             // [m/s]
  double vy = 0.0;             // [m/s]
  double r = 0.0;              // yaw rate [rad/s]
  double delta = 0.0;          // steering angle [rad]
  double T = 0.0;              // driver command [-]
  double steer_rate = 0.0;     // d delta/dt [rad/s]
  double throttle_rate = 0.0;  // dT/dt [1/s]
  double time = 0.0;           // time since the start line [s]
  double x = 0.0;              // position [m]
  double y = 0.0;
  double psi = 0.0;    // direction of travel: centre-line heading + mu + atan(vy/vx) (0 = +x) [rad]
  double kappa = 0.0;  // curvature of the driven line, a_n / v^2 from the model [1/m]
  double s_line = 0.0;  // arc length along the exported points [m]
  double ax = 0.0;      // body-frame accelerations [m/s^2]
  double ay = 0.0;
  int interval = 0;  // the LTO grid interval the point lies in

  double speed() const { return std::hypot(vx, vy); }
  // Acceleration along and across the direction of travel [m/s^2] (left positive).
  double tangentialAcceleration() const { return (vx * ax + vy * ay) / speed(); }
  double normalAcceleration() const { return (vx * ay - vy * ax) / speed(); }
};

struct LtoResult {
  LtoStatus status = LtoStatus::Failed;
  std::string message;       // why, in words, when not solved
  std::string ipopt_status;  // Ipopt's own return code name
  double lap_time_s = 0.0;
  double objective = 0.0;
  int iterations = 0;
  double solve_time_s = 0.0;  // wall time of the Ipopt solve
  int nodes = 0;              // the paper's N (N + 1 intervals), after refinement
  double track_length_m = 0.0;
  double ds_m = 0.0;  // mean interval length; min and max differ after refinement
  double ds_min_m = 0.0;
  double ds_max_m = 0.0;
  int refinements = 0;  // mesh refinement rounds that were solved
  // Ipopt runs the block-chain KKT solver could not take and MUMPS solved instead
  // (LtoLinearSolver::BlockChain).
  int linear_solver_fallbacks = 0;
  // The one the solves used: as asked for (an energy budget's row is the block chain's border,
  // bordered_kkt.hpp); single solves that fell back are counted in linear_solver_fallbacks.
  LtoLinearSolver linear_solver = LtoLinearSolver::BlockChain;
  LtoScheme scheme = LtoScheme::HermiteSimpson;
  ModelKind model = ModelKind::Paper;  // the equations the line was planned with
  int collocation_points = 0;
  // How far the exported line asks for more than the model gives: max over the exported points
  // of (v^2 |kappa| - |a_n|) / (lambda D g), kappa from the points' x, y alone (three-point
  // circles), a_n the model's normal acceleration there (path_consistency.hpp).
  double max_path_accel_excess = 0.0;
  double max_path_accel_excess_s_m = 0.0;  // where: centre-line s of that row
  double max_path_accel_mps2 = 0.0;        // max v^2 |kappa| from the x, y of the exported points
  double grip_accel_mps2 = 0.0;            // lambda D g of the car, the model's cornering limit
  // How far the car's outline passes the LTO's own track bounds (the corridor, less the
  // allowance for the rows between collocation points) at any collocation point or exported row.
  double max_track_violation_m = 0.0;
  // The corridor the line was planned in (the vehicle's car width, length and edge margin) and
  // the exported line's smallest distance to it: min over the rows of the car outline's
  // clearance to the corridor's edges [m] (negative: a row outside it).
  Corridor corridor;
  double min_corridor_clearance_m = 0.0;
  double max_friction_violation = 0.0;  // max over nodes of (ellipse value - 1), >= 0
  double max_periodicity_error = 0.0;   // max |x_0 - f_s^d(x_N, u_N)| over the state
  double max_defect = 0.0;              // max dynamics defect over all nodes
  // The accumulator energy of the lap [kWh]: the integral over the collocation points of the
  // drive power / drivetrain efficiency less the regenerated braking power (powertrain.hpp,
  // without the NLP's smoothing of the kink), and the largest power drawn [kW].
  double energy_per_lap_kwh = 0.0;
  double max_accumulator_power_kw = 0.0;
  // With an energy budget (LtoOptions::energy_per_lap_kwh): the budget, and what one more kWh
  // of it is worth, d(lap time)/d(budget) [s/kWh] (negative; 0 when the budget does not bind):
  // the budget row's multiplier -lambda with the regulariser's share taken off by the
  // sensitivities' adjoint (LtoSensitivities::lap_seconds_per_kwh). Without that adjoint
  // (sensitivities off, or a K it cannot factorise: lap_seconds_per_kwh empty) it is -lambda,
  // the objective's derivative.
  std::optional<double> energy_budget_kwh;
  std::optional<double> seconds_per_kwh;
  std::vector<RaceLinePoint> points;
  // d(lap time)/d(parameter) for the vehicle file's parameters, from the solution's multipliers
  // (lap_time_sensitivity.hpp); computed when LtoOptions::sensitivities and the solve converged.
  LtoSensitivities sensitivities;

  bool solved() const { return status == LtoStatus::Solved; }
};

}  // namespace pitwall
