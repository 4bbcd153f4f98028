#include "solver/lto/lto_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <limits>
#include <mutex>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include "solver/kkt/ma27_bridge.hpp"
#include "solver/lto/collocation_interpolant.hpp"
#include "solver/lto/lap_energy.hpp"
#include "solver/lto/lap_time_sensitivity.hpp"
#include "solver/lto/lto_defects.hpp"
#include "solver/lto/lto_initial_guess.hpp"
#include "solver/lto/lto_nlp.hpp"
#include "solver/lto/path_consistency.hpp"
#include "solver/lto/race_line_sampling.hpp"
#include "solver/track/track.hpp"

namespace pitwall {
namespace {

std::mutex& ipoptMutex() {
  static std::mutex m;
  return m;
}

const char* ipoptReturnName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown";
}

LtoStatus statusFor(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      return LtoStatus::Solved;
    case Ipopt::Infeasible_Problem_Detected:
      return LtoStatus::Infeasible;
    case Ipopt::Maximum_Iterations_Exceeded:
      return LtoStatus::IterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return LtoStatus::TimeLimit;
    case Ipopt::User_Requested_Stop:
      return LtoStatus::Cancelled;
    default:
      return LtoStatus::Failed;
  }
}

std::string messageFor(LtoStatus status, const std::string& ipopt_name, const LtoOptions& o) {
  switch (status) {
    case LtoStatus::Solved:
      return "";
    case LtoStatus::Infeasible:
      if (o.energy_per_lap_kwh) {
        return "Ipopt found no race line within the energy budget of " +
               kwhText(*o.energy_per_lap_kwh) + " per lap (" + ipopt_name +
               "): the budget is probably below what a lap of this track takes; raise "
               "energy_per_lap_kwh";
      }
      return "Ipopt found no race line that satisfies the constraints (" + ipopt_name +
             "): the track is probably too narrow or too tight for this car";
    case LtoStatus::IterationLimit:
      return "no convergence within " + std::to_string(o.max_iterations) + " iterations";
    case LtoStatus::TimeLimit:
      return "no convergence within the CPU time limit of " + std::to_string(o.max_cpu_time_s) +
             " s";
    case LtoStatus::Cancelled:
      return "cancelled";
    case LtoStatus::Failed:
      if (o.energy_per_lap_kwh) {
        return "Ipopt failed: " + ipopt_name + " (with the energy budget of " +
               kwhText(*o.energy_per_lap_kwh) +
               " per lap: a budget near the least a lap of this track takes leaves Ipopt "
               "little room; raise energy_per_lap_kwh)";
      }
      return "Ipopt failed: " + ipopt_name;
  }
  return ipopt_name;
}

// Race lines are exported at most this far apart in s: at 0.5 m a consumer's linear
// interpolation (or three-point curvature) of the file stays within a fraction of a percent of
// the sampled polynomial on the tightest FS hairpins (R ~ 4 m).
constexpr double kMaxExportSpacing = 0.5;

// Refinement targets (the export samples its rows closer by the same threshold): an exported point
// whose path acceleration exceeds the model's by more than 1% of the grip, or a car corner more
// than 2 mm past an edge, splits its interval and those of its two neighbouring rows (its
// three-point circle spans them). Halving beats cutting into as many pieces as an h^2 error model
// predicts: measured on FSG, the excess where the steering rate turns does not shrink with h^2, and
// the extra points are spent elsewhere.
constexpr double kRefineExcess = 0.01;
constexpr double kRefineTrackViolation = 0.002;

// How far inside the widths of d the car's farthest corner is [m], negative when past an edge.
double trackClearance(const VehicleParams& p, const State& x, const StageData& d) {
  const auto track_rows = trackConstraints(p, x);
  const auto upper = stageInequalityUpperBounds(d);
  double nearest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kTrackConstraints; ++i) nearest = std::min(nearest, upper[i] - track_rows[i]);
  return nearest;
}

// How far the car's farthest corner is past an edge [m], 0 when inside.
double trackExcess(const VehicleParams& p, const State& x, const StageData& d) {
  return std::max(0.0, -trackClearance(p, x, d));
}

State pointState(const RaceLinePoint& pt) {
  return {pt.n, pt.mu, pt.vx, pt.vy, pt.r, pt.delta, pt.T};
}

// An exported row may pass the corridor by Ipopt's tolerance on the constraints, not more.
constexpr double kCorridorToleranceM = 1e-6;

// What the car drives between collocation points counts too: against the LTO's own bounds
// (max_track_violation_m) and against the corridor (min_corridor_clearance_m).
void trackFiguresOfSamples(const Track& track, const VehicleParams& p, double inset,
                           LtoResult& result) {
  result.corridor = corridorOf(p);
  result.min_corridor_clearance_m = std::numeric_limits<double>::infinity();
  for (const RaceLinePoint& pt : result.points) {
    const State x = pointState(pt);
    result.max_track_violation_m =
        std::max(result.max_track_violation_m, trackExcess(p, x, stageDataAt(track, pt.s, inset)));
    result.min_corridor_clearance_m =
        std::min(result.min_corridor_clearance_m,
                 trackClearance(p, x, stageDataAt(track, pt.s, p.edge_margin)));
  }
}

// Fills the race line and the quality figures from the solution vector.
void describeSolution(const Track& track, const VehicleParams& p, const LtoGrid& grid,
                      const std::vector<double>& z, LtoResult& result) {
  const SchemeTable& table = schemeTable(grid.scheme);
  const int count = grid.pointCount();
  std::vector<double> rates(static_cast<std::size_t>(count) * State::kSize);
  double objective = 0.0;
  for (int k = 0; k < count; ++k) {
    std::array<double, kStageVars> zk;
    for (int i = 0; i < kStageVars; ++i) zk[i] = z[k * kStageVars + i];
    const StageData& d = grid.stages[k];
    const auto out = evaluateStage(p, zk, d);
    for (int i = 0; i < State::kSize; ++i) rates[k * State::kSize + i] = out.rate[i];
    objective += pointCost(out, grid.time_weight[k], grid.regularization_weight[k]);
    result.max_track_violation_m =
        std::max(result.max_track_violation_m, trackExcess(p, stageState(zk), d));
    const auto upper = stageInequalityUpperBounds(d);
    for (int i = kTrackConstraints; i < powerRowIndex(p); ++i) {
      result.max_friction_violation =
          std::max(result.max_friction_violation, out.inequalities[i] - upper[i]);
    }
  }
  const int intervals = grid.intervalCount();
  for (int k = 0; k < intervals; ++k) {
    for (int b = 0; b < table.defect_blocks; ++b) {
      for (int i = 0; i < State::kSize; ++i) {
        const double defect =
            std::abs(defectValue(grid, table.block[b], k, i, z.data(), rates.data()));
        result.max_defect = std::max(result.max_defect, defect);
        if (k == intervals - 1) {
          result.max_periodicity_error = std::max(result.max_periodicity_error, defect);
        }
      }
    }
  }
  result.objective = objective;
  const LapEnergy energy = lapEnergy(p, grid, z);
  result.energy_per_lap_kwh = energy.energy_kwh;
  result.max_accumulator_power_kw = energy.max_accumulator_power_kw;
  SampledRaceLine line = sampleRaceLine(track, p, grid, z, kMaxExportSpacing, kRefineExcess);
  result.lap_time_s = line.lap_time_s;
  result.points = std::move(line.points);
  const PathConsistency consistency = measurePathConsistency(result.points, p);
  result.max_path_accel_excess = consistency.max_excess;
  result.max_path_accel_excess_s_m = consistency.worst_s;
  result.max_path_accel_mps2 = consistency.max_path_accel;
  result.grip_accel_mps2 = consistency.grip_accel;
}

}  // namespace

const char* toString(LtoStatus status) {
  switch (status) {
    case LtoStatus::Solved:
      return "solved";
    case LtoStatus::Infeasible:
      return "infeasible";
    case LtoStatus::IterationLimit:
      return "iteration_limit";
    case LtoStatus::TimeLimit:
      return "time_limit";
    case LtoStatus::Cancelled:
      return "cancelled";
    case LtoStatus::Failed:
      return "failed";
  }
  return "failed";
}

namespace {

struct IpoptRun {
  Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
  int iterations = 0;
  std::vector<double> solution;
  LtoMultipliers multipliers;
  // The block chain refused a system of this run (its dimension or pattern did not fit).
  bool linear_solver_failed = false;
  // Solved with the car's own smoothing of an energy budget's kink: nothing left to narrow.
  bool own_kink = false;
  // The block chain's analysis of the run's KKT system, for the sensitivities' adjoint.
  std::shared_ptr<BlockChainKkt> kkt;
};

// One Ipopt solve of the LTO on `grid` from `guess`. Progress is reported as `where` says (the
// grid, the stage, and in `iteration` the iterations of the solves before this one), so a
// multi-grid solve reports one sequence that ends at the result's iteration count.
IpoptRun runIpopt(const VehicleParams& vehicle, const LtoGrid& grid, double vx_max,
                  std::vector<double> guess, const LtoOptions& options,
                  const LtoProgressCallback& progress, const LtoProgress& where, int max_iterations,
                  LtoLinearSolver linear_solver, const LtoMultipliers* warm) {
  LtoProgressCallback shifted;
  if (progress) {
    shifted = [&progress, where](const LtoProgress& p) {
      LtoProgress q = where;
      q.solve_iteration = p.iteration;
      q.iteration = where.iteration + p.iteration;
      q.objective = p.objective;
      q.primal_infeasibility = p.primal_infeasibility;
      q.dual_infeasibility = p.dual_infeasibility;
      q.barrier_parameter = p.barrier_parameter;
      return progress(q);
    };
  }
  // Ipopt owns its TNLP through an intrusive SmartPtr, which must be handed a new'd object.
  Ipopt::SmartPtr<LtoNlp> nlp =
      new LtoNlp(vehicle, grid, vx_max, std::move(guess), shifted, options.energy_per_lap_kwh);
  if (warm) nlp->setStartingMultipliers(*warm);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto opts = app->Options();
  opts->SetIntegerValue("print_level", options.print_level);
  opts->SetStringValue("sb", "yes");
  std::optional<BlockChainMa27Scope> chain;
  if (linear_solver == LtoLinearSolver::BlockChain) {
    const SchemeTable& table = schemeTable(grid.scheme);
    // An energy budget's row reaches every point: the border around the chain.
    chain.emplace(LtoKktShape{grid.pointCount(), grid.intervalCount(), table.points_per_interval,
                              table.defect_blocks * State::kSize, stageInequalityCount(vehicle),
                              kStageVars, options.energy_per_lap_kwh ? 1 : 0});
    // Ipopt's MA27 interface, with the block chain behind it (ma27_bridge.hpp). The system is
    // not scaled: Ipopt would need HSL's MC19 for that, and MUMPS runs unscaled here too.
    opts->SetStringValue("linear_solver", "ma27");
    opts->SetStringValue("linear_system_scaling", "none");
  } else {
    opts->SetStringValue("linear_solver", "mumps");
    // QAMD ordering and a tight MUMPS workspace: Ipopt's default (1000% extra) made every
    // factorisation allocate and clear far more memory than the banded KKT system needs; Ipopt
    // grows it again by itself if MUMPS runs short (docs/lto.md).
    opts->SetIntegerValue("mumps_pivot_order", 6);
    opts->SetIntegerValue("mumps_mem_percent", 10);
  }
  opts->SetStringValue("mu_strategy", "adaptive");
  opts->SetNumericValue("tol", options.tolerance);
  opts->SetNumericValue("constr_viol_tol", 1e-6);
  opts->SetNumericValue("acceptable_tol", 1e-4);
  opts->SetNumericValue("acceptable_constr_viol_tol", 1e-5);
  opts->SetIntegerValue("max_iter", max_iterations);
  opts->SetNumericValue("max_cpu_time", options.max_cpu_time_s);
  // The adaptive barrier's oracle raised mu from 0.1 to 2.5 in FSG's first iterations: the
  // barrier then outweighed the lap time, the iterate slowed to a 39 s lap and Ipopt spent 18
  // iterations with a large Hessian regularisation before it came back. Capped at its initial
  // value, FSG took 48 instead of 68 iterations and the 24 FS-size tracks 1409 instead of 1584.
  opts->SetNumericValue("mu_max", 0.1);
  if (warm) {
    // A refined grid starts at the coarser solution, primal and dual, instead of with every
    // variable pushed 1% of its range inside its bounds and the multipliers reset (which cost
    // each refinement round 7-20 iterations from a point 0.005% off the optimum). The slacks
    // get a larger push: the new points start infeasible by the very excess that made the
    // refinement (2e-2 on FSG), and slacks held within 1e-8 of their bounds then cut the
    // first steps to 1% of a Newton step. On the 24 FS-size tracks (iterations in all): cold
    // 1409, warm 1343, warm with the slacks pushed 1e-3 1174 (3e-4: 1183, 1e-2: 1239).
    opts->SetStringValue("warm_start_init_point", "yes");
    for (const char* option :
         {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_mult_bound_push"}) {
      opts->SetNumericValue(option, 1e-8);
    }
    opts->SetNumericValue("warm_start_slack_bound_push", 1e-3);
    opts->SetNumericValue("warm_start_slack_bound_frac", 1e-3);
  }
  // Ipopt reads ./ipopt.opt by default; a service must not change behaviour with its working
  // directory, so only an explicitly named file is read (for experiments).
  const char* options_file = std::getenv("PITWALL_IPOPT_OPTIONS_FILE");
  IpoptRun run;
  run.status = app->Initialize(options_file ? options_file : "");
  if (run.status == Ipopt::Solve_Succeeded) {
    run.status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  }
  if (Ipopt::IsValid(app->Statistics())) run.iterations = app->Statistics()->IterationCount();
  if (run.iterations == 0) run.iterations = nlp->lastIteration();
  if (nlp->finalized()) {
    run.solution = nlp->solution();
    run.multipliers = nlp->multipliers();
  }
  run.linear_solver_failed = chain && chain->rejected();
  // Only a converged run can be the result the sensitivities are taken at; a failed one's
  // analysis would stay in memory beside its retry's.
  const bool result_candidate =
      run.status == Ipopt::Solve_Succeeded || run.status == Ipopt::Solved_To_Acceptable_Level;
  if (chain && !run.linear_solver_failed && result_candidate) run.kkt = chain->releaseSolver();
  return run;
}

// Periodic linear interpolation in s of the point variables from a coarse grid onto a fine one
// (a coarse forward-Euler grid has no better interpolant).
std::vector<double> interpolateStages(const LtoGrid& coarse, const std::vector<double>& zc,
                                      const LtoGrid& fine) {
  const int nc = coarse.pointCount();
  std::vector<double> z(static_cast<size_t>(fine.pointCount()) * kStageVars);
  for (int k = 0; k < fine.pointCount(); ++k) {
    const auto after = std::upper_bound(coarse.s.begin(), coarse.s.end(), fine.s[k]);
    const int j = std::max(0, static_cast<int>(after - coarse.s.begin()) - 1);
    const double t = std::clamp((fine.s[k] - coarse.s[j]) / coarse.pointGap(j), 0.0, 1.0);
    const int next = (j + 1) % nc;
    for (int i = 0; i < kStageVars; ++i) {
      z[k * kStageVars + i] = (1.0 - t) * zc[j * kStageVars + i] + t * zc[next * kStageVars + i];
    }
  }
  return z;
}

// A Hermite-Simpson solution on a refined grid: the points it keeps, or turns into nodes, start
// where they were, the new ones on the solution's own interpolant. Against linear
// interpolation this saved 27 of 104 Ipopt iterations on Spielberg (refinement rounds of
// 14/11/7 instead of 20/19/20 iterations).
std::vector<double> resampleSolution(const VehicleParams& vehicle, const LtoGrid& from,
                                     const std::vector<double>& z, const LtoGrid& to) {
  const CollocationInterpolant trajectory(vehicle, from, z);
  std::vector<double> out(static_cast<size_t>(to.pointCount()) * kStageVars);
  for (int p = 0; p < to.pointCount(); ++p) {
    const PointVars v = trajectory.at(to.s[p]);
    std::copy(v.begin(), v.end(), out.begin() + static_cast<std::ptrdiff_t>(p) * kStageVars);
  }
  return out;
}

bool stopped(Ipopt::ApplicationReturnStatus s) {
  return s == Ipopt::User_Requested_Stop || s == Ipopt::Maximum_CpuTime_Exceeded;
}

bool converged(Ipopt::ApplicationReturnStatus s) {
  return s == Ipopt::Solve_Succeeded || s == Ipopt::Solved_To_Acceptable_Level;
}

constexpr int kCoarseNodes = 250;
// The coarse grid must still be a stable discretisation: forward Euler needs steps of at most
// 2.5 m (lto_options.hpp), so an F1 circuit's coarse grid has ~1600 nodes, not 250;
// Hermite-Simpson takes twice its largest default step.
double maxCoarseNodeSpacing(LtoScheme scheme) {
  return scheme == LtoScheme::Euler ? 2.5 : 6.0;
}

int coarseNodes(double length, LtoScheme scheme) {
  return std::max(kCoarseNodes,
                  static_cast<int>(std::ceil(length / maxCoarseNodeSpacing(scheme))) - 1);
}
constexpr int kDirectIterationBudget = 100;
constexpr int kRefinedIterationBudget = 100;
constexpr double kCautiousGuessGrip = 0.35;

std::vector<int> intervalsToRefine(const Track& track, const VehicleParams& p, const LtoGrid& grid,
                                   const std::vector<RaceLinePoint>& pts) {
  const std::vector<double> excess = pathAccelExcess(pts, p);
  const int intervals = grid.intervalCount();
  std::vector<int> pieces(intervals, 1);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const RaceLinePoint& pt = pts[i];
    const StageData d = stageDataAt(track, pt.s, grid.inset);
    if (excess[i] <= kRefineExcess && trackExcess(p, pointState(pt), d) <= kRefineTrackViolation) {
      continue;
    }
    // The row's three-point circle reaches into its neighbours' intervals.
    const std::size_t n = pts.size();
    for (std::size_t j : {(i + n - 1) % n, i, (i + 1) % n}) pieces[pts[j].interval] = 2;
  }
  return pieces;
}

// An energy budget's row carries the accumulator power's kink, smoothed over
// VehicleParams::accumulator_kink_w. Solved at 100 W from the start, Ipopt cycled on FSG at
// 0.06 kWh (1000 iterations without convergence: its Newton steps jump across the kink at the
// many points where the line lifts and coasts); with 1 kW it took 671 iterations, with 3 kW 44,
// but 3 kW overstates the energy by 5% there. So the solve starts wide and narrows, each step
// warm from the last: 3000, 1000, then the car's 300 W (a last step to 100 W still cycled at
// 0.0597 kWh) took 75 iterations in all on FSG at 80% of its free lap's energy.
constexpr double kWideKinkW = 3000.0;
constexpr double kNarrowingKinksW[] = {1000.0};

// The car an energy-budget solve starts with: the wide kink (the others: the car itself).
VehicleParams startingCar(const VehicleParams& vehicle, const LtoOptions& options) {
  VehicleParams v = vehicle;
  if (options.energy_per_lap_kwh) v.accumulator_kink_w = std::max(kWideKinkW, v.accumulator_kink_w);
  return v;
}

// The budget's kink narrowed from the wide start to the car's own width, each solve warm from
// the last on the same grid; a solve that does not converge ends it as the result.
void narrowKink(const VehicleParams& vehicle, const LtoGrid& grid, double vx_max,
                const LtoOptions& options, const LtoProgressCallback& progress, LtoProgress where,
                IpoptRun& run, int& iterations) {
  if (!options.energy_per_lap_kwh) return;
  std::vector<double> widths(std::begin(kNarrowingKinksW), std::end(kNarrowingKinksW));
  widths.push_back(vehicle.accumulator_kink_w);
  VehicleParams car = startingCar(vehicle, options);
  where.stage = "energy";
  for (const double w : widths) {
    if (!converged(run.status)) return;
    if (w >= car.accumulator_kink_w) continue;
    car.accumulator_kink_w = w;
    where.iteration = iterations;
    IpoptRun next = runIpopt(car, grid, vx_max, run.solution, options, progress, where,
                             options.max_iterations, options.linear_solver, &run.multipliers);
    iterations += next.iterations;
    run = std::move(next);
  }
}

// A budget no lap can keep is refused before Ipopt spends its iterations finding that out.
void checkEnergyBudget(const VehicleParams& vehicle, const LtoGrid& grid,
                       const LtoOptions& options) {
  if (!options.energy_per_lap_kwh) return;
  const double budget = *options.energy_per_lap_kwh;
  if (!(std::isfinite(budget) && budget > 0.0)) {
    throw std::invalid_argument("energy_per_lap_kwh must be a positive number of kWh");
  }
  const double least = minimumLapEnergyKwh(vehicle, grid);
  if (budget < least) {
    throw std::invalid_argument("energy_per_lap_kwh: " + budgetBelowLeastText(budget, least));
  }
}

// A result that so far says what was asked for.
LtoResult resultFor(const LtoGrid& grid, const LtoOptions& options) {
  LtoResult result;
  result.track_length_m = grid.length;
  result.scheme = options.scheme;
  result.model = options.model;
  result.linear_solver = options.linear_solver;
  return result;
}

// The result's figures, checks and sensitivities from the last run on `grid`.
void finishResult(const Track& track, const VehicleParams& file_vehicle,
                  const VehicleParams& vehicle, const LtoOptions& options, const LtoGrid& grid,
                  const IpoptRun& run, int iterations, double solve_time_s, LtoResult& result) {
  result.nodes = grid.intervalCount() - 1;
  result.collocation_points = grid.pointCount();
  result.ds_m = grid.meanIntervalLength();
  result.ds_min_m = *std::min_element(grid.interval_ds.begin(), grid.interval_ds.end());
  result.ds_max_m = *std::max_element(grid.interval_ds.begin(), grid.interval_ds.end());
  result.solve_time_s = solve_time_s;
  result.iterations = iterations;
  result.energy_budget_kwh = options.energy_per_lap_kwh;
  if (options.energy_per_lap_kwh && converged(run.status)) {
    result.seconds_per_kwh = -run.multipliers.energy;
  }
  result.ipopt_status = ipoptReturnName(run.status);
  result.status = statusFor(run.status);
  result.message = messageFor(result.status, result.ipopt_status, options);

  double collocation_track_violation = 0.0;
  if (run.solution.size() == grid.s.size() * kStageVars) {
    describeSolution(track, vehicle, grid, run.solution, result);
    collocation_track_violation = result.max_track_violation_m;
    trackFiguresOfSamples(track, vehicle, grid.inset, result);
  }
  if (result.status == LtoStatus::Solved) {
    // Ipopt's acceptable level is a looser test; never hand out a line that breaks the model.
    bool finite = std::isfinite(result.lap_time_s);
    for (const RaceLinePoint& pt : result.points) finite = finite && std::isfinite(pt.x + pt.vx);
    if (!finite || collocation_track_violation > 1e-3 || result.max_defect > 1e-3 ||
        result.max_friction_violation > 1e-3) {
      result.status = LtoStatus::Failed;
      result.message = "the solution Ipopt returned violates the model (track " +
                       std::to_string(collocation_track_violation) + " m, defect " +
                       std::to_string(result.max_defect) + ", friction " +
                       std::to_string(result.max_friction_violation) + ")";
    } else if (result.min_corridor_clearance_m < -kCorridorToleranceM) {
      result.status = LtoStatus::Failed;
      result.message = "the race line leaves the corridor (" + describeCorridor(result.corridor) +
                       ") by " + std::to_string(-result.min_corridor_clearance_m) +
                       " m between collocation points: the grid is too coarse for this track (" +
                       std::to_string(result.ds_m) + " m steps); use more nodes";
    }
  }
  if (result.solved() && options.sensitivities) {
    // An extra on a race line that is already good: a failure here (memory in a worker near its
    // limit) must not lose the line.
    try {
      result.sensitivities = lapTimeSensitivities(file_vehicle, options, grid, run.solution,
                                                  run.multipliers, run.kkt.get());
      if (result.seconds_per_kwh && result.sensitivities.lap_seconds_per_kwh) {
        result.seconds_per_kwh = result.sensitivities.lap_seconds_per_kwh;
      }
    } catch (const std::exception& e) {
      result.sensitivities = LtoSensitivities{};
      result.sensitivities.error = e.what();
    }
  }
}

// The Ipopt solves of one LTO call and the bookkeeping they share: the LTO's car, the
// iterations over every solve, where the progress reports are, the linear solver's fallback.
class GridSolves {
 public:
  GridSolves(const Track& track, const VehicleParams& vehicle, const LtoOptions& options,
             const LtoProgressCallback& progress, LtoResult& result)
      : track_(track),
        vehicle_(vehicle),
        starting_(startingCar(vehicle, options)),
        options_(options),
        progress_(progress),
        result_(result) {
    vx_max_ = ltoSpeedLimit(vehicle, options);
  }

  // Which smoothing of an energy budget's kink a solve takes: the wide one a solve from afar
  // starts with (startingCar), or the car's own (a point that already kept the budget).
  enum class Kink { Starting, Own };

  double vxMax() const { return vx_max_; }
  int iterations() const { return iterations_; }
  LtoProgress& where() { return where_; }

  // Grid `number` (0 the coarse start, 1 the grid asked for, + 1 per refinement round) and the
  // stage of its next solve.
  void onGrid(int number, const char* stage) {
    where_.grid = number;
    where_.stage = stage;
  }

  IpoptRun attempt(const LtoGrid& g, std::vector<double> guess, int max_iter,
                   const LtoMultipliers* warm = nullptr, Kink kink = Kink::Starting) {
    const VehicleParams& car = kink == Kink::Own ? vehicle_ : starting_;
    const bool chain = options_.linear_solver == LtoLinearSolver::BlockChain;
    where_.iteration = iterations_;
    where_.grid_nodes = g.intervalCount() - 1;
    IpoptRun r = runIpopt(car, g, vx_max_, chain ? guess : std::move(guess), options_, progress_,
                          where_, max_iter, options_.linear_solver, warm);
    iterations_ += r.iterations;
    if (r.linear_solver_failed && !stopped(r.status)) {
      ++result_.linear_solver_fallbacks;
      where_.iteration = iterations_;
      where_.stage = "fallback";
      r = runIpopt(car, g, vx_max_, std::move(guess), options_, progress_, where_, max_iter,
                   LtoLinearSolver::Mumps, warm);
      iterations_ += r.iterations;
    }
    where_.stage = "retry";  // what another solve of this grid would be
    r.own_kink = kink == Kink::Own;
    return r;
  }

  // Mesh refinement: halve the intervals where the line between the collocation points asks
  // for more than the model gives, and solve again from the interpolated solution, at most
  // options.max_refinements rounds from `grid`.
  // The refined grid starts at the run's kink (from the initial guess again: the wide one).
  void refine(LtoGrid& grid, IpoptRun& run) {
    const Kink kink = run.own_kink ? Kink::Own : Kink::Starting;
    for (int round = 0; options_.refine && options_.scheme != LtoScheme::Euler &&
                        round < options_.max_refinements && converged(run.status);
         ++round) {
      LtoResult trial;
      describeSolution(track_, vehicle_, grid, run.solution, trial);
      const std::vector<int> pieces = intervalsToRefine(track_, vehicle_, grid, trial.points);
      const int total = std::accumulate(pieces.begin(), pieces.end(), 0);
      if (total == grid.intervalCount() || total > options_.max_intervals) break;
      LtoGrid fine = refineLtoGrid(track_, grid, pieces);
      // From the coarser solution a refined grid usually converges in 7-20 iterations. When it
      // does not, Ipopt has strayed (an early step into high infeasibility): on the 21_05_2023
      // centre line with D = 1.8 and m = 190 kg it ended at a point of local infeasibility
      // after 933 iterations, and the coarse line, 2 cm past an edge between its points,
      // failed; on berlin_2018 with D = 1.6, m = 150 kg two refined grids wandered 527 and 910
      // iterations. So it gets a short budget, then the usual guess on the refined grid is a
      // fresh try.
      const int refined_budget = std::min(options_.max_iterations, kRefinedIterationBudget);
      const LtoMultipliers warm =
          resampleMultipliers(grid, run.multipliers, fine, stageInequalityCount(vehicle_));
      onGrid(result_.refinements + 2, "start");
      // Not two analyses in memory at once; a coarse run kept as the result then makes its own.
      run.kkt.reset();
      IpoptRun refined = attempt(fine, resampleSolution(vehicle_, grid, run.solution, fine),
                                 refined_budget, &warm, kink);
      if (!converged(refined.status) && !stopped(refined.status)) {
        refined = attempt(fine, ltoInitialGuess(vehicle_, fine, vx_max_), options_.max_iterations);
      }
      if (stopped(refined.status)) {
        run = std::move(refined);
        grid = std::move(fine);
        break;
      }
      if (!converged(refined.status)) break;  // keep the last converged grid
      run = std::move(refined);
      grid = std::move(fine);
      ++result_.refinements;
    }
  }

  // An energy budget's kink narrowed to the car's own on the last grid (no budget: nothing).
  void narrowKink(const LtoGrid& grid, IpoptRun& run) {
    if (run.own_kink || !options_.energy_per_lap_kwh) return;
    where_.grid = result_.refinements + 1;
    pitwall::narrowKink(vehicle_, grid, vx_max_, options_, progress_, where_, run, iterations_);
    run.own_kink = converged(run.status);
  }

  // The kink narrowed on a grid refined for the wide one, then refined for the car's own: the
  // narrowed line moves, and on FSG at 0.05 kWh (300 nodes) it left the corridor by 0.3 mm
  // between collocation points of the grid refined before. Without a budget: nothing.
  void narrowKinkAndRefine(LtoGrid& grid, IpoptRun& run) {
    const bool narrowing = options_.energy_per_lap_kwh && !run.own_kink;
    narrowKink(grid, run);
    if (narrowing && run.own_kink) refine(grid, run);
  }

 private:
  const Track& track_;
  const VehicleParams& vehicle_;
  const VehicleParams starting_;  // the car with the wide kink of a budget (startingCar)
  const LtoOptions& options_;
  LtoProgressCallback progress_;  // a copy: callers pass temporaries
  LtoResult& result_;
  double vx_max_ = 0.0;
  int iterations_ = 0;  // Ipopt iterations over all attempts
  LtoProgress where_;
};

// The grid of a solution for a car whose edge margin (and so the LTO's inset) may differ.
LtoGrid gridForCar(const LtoSolutionPoint& from, const VehicleParams& vehicle,
                   const LtoOptions& options, const char* caller) {
  LtoGrid grid = from.grid;
  if (grid.scheme != options.scheme) {
    throw std::invalid_argument(std::string(caller) +
                                ": the options' scheme is not the solution's");
  }
  const double inset_change = ltoInset(vehicle, options.scheme) - grid.inset;
  grid.inset += inset_change;
  for (StageData& d : grid.stages) {
    d.width_left -= inset_change;
    d.width_right -= inset_change;
  }
  if (from.z.size() != grid.s.size() * kStageVars) {
    throw std::invalid_argument(std::string(caller) + ": the solution does not match its grid");
  }
  return grid;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The LTO's car (the lags stay out, its time scale; the wheels' inertia and rate limits in),
// with the options every entry point refuses before a solve.
VehicleParams checkedLtoVehicle(const VehicleParams& file_vehicle, const LtoOptions& options) {
  VehicleParams vehicle = ltoVehicle(file_vehicle, options);
  if (options.vx_max && !(*options.vx_max > vehicle.vx_min)) {
    throw std::invalid_argument("vmax must exceed the vehicle's vx_min of " +
                                std::to_string(vehicle.vx_min) + " m/s");
  }
  if (options.max_iterations < 1) throw std::invalid_argument("max_iterations must be >= 1");
  return vehicle;
}

}  // namespace

LtoResult solveLto(const Track& track, const VehicleParams& file_vehicle, const LtoOptions& options,
                   const LtoProgressCallback& progress, LtoSolutionPoint* last) {
  const VehicleParams vehicle = checkedLtoVehicle(file_vehicle, options);
  LtoGrid grid =
      makeLtoGrid(track, options.nodes, options.scheme, ltoInset(vehicle, options.scheme));
  checkEnergyBudget(vehicle, grid, options);

  LtoResult result = resultFor(grid, options);
  GridSolves solves(track, vehicle, options, progress, result);
  const double vx_max = solves.vxMax();

  std::lock_guard<std::mutex> lock(ipoptMutex());
  const auto start = std::chrono::steady_clock::now();
  IpoptRun run;
  solves.where().max_grids =
      1 + (options.refine && options.scheme != LtoScheme::Euler ? options.max_refinements : 0);
  // Direct solve from the quasi-steady-state guess: enough for most tracks. When it does not
  // converge within a short budget (Ipopt sometimes strays: an early long step into high
  // infeasibility), a grid with room for a coarser one solves that first and starts from it;
  // a small grid tries the cautious guess below, and then the usual guess with the whole budget.
  // Giving the first try the whole budget on a small grid cost track_2's centre line with
  // D = 1.4, m = 150 kg 630 iterations to a point of local infeasibility before the cautious
  // guess solved it in 23.
  const int coarse_nodes = coarseNodes(grid.length, options.scheme);
  const bool can_coarsen = options.nodes > 2 * coarse_nodes;
  const int direct_budget = std::min(options.max_iterations, kDirectIterationBudget);
  const bool budget_left = options.max_iterations > direct_budget;
  solves.onGrid(1, "start");
  run = solves.attempt(grid, ltoInitialGuess(vehicle, grid, vx_max), direct_budget);
  if (can_coarsen && budget_left && !converged(run.status) && !stopped(run.status)) {
    const LtoGrid coarse = makeLtoGrid(track, coarse_nodes, options.scheme, grid.inset);
    solves.onGrid(0, "coarse");
    const IpoptRun first =
        solves.attempt(coarse, ltoInitialGuess(vehicle, coarse, vx_max), options.max_iterations);
    solves.onGrid(1, "retry");
    if (converged(first.status)) {
      run = solves.attempt(grid, interpolateStages(coarse, first.solution, grid),
                           options.max_iterations);
    } else if (stopped(first.status)) {
      run = first;
    } else {
      run = solves.attempt(grid, ltoInitialGuess(vehicle, grid, vx_max), options.max_iterations);
    }
  }
  // Ipopt can end "infeasible" at a local point from a fast guess (track_1_cones with D = 1.8,
  // m = 150 kg, a car with more grip than the default); a slower guess starts further from the
  // friction limit.
  if (!converged(run.status) && !stopped(run.status)) {
    run = solves.attempt(grid, ltoInitialGuess(vehicle, grid, vx_max, kCautiousGuessGrip),
                         options.max_iterations);
  }
  if (!can_coarsen && budget_left && !converged(run.status) && !stopped(run.status)) {
    run = solves.attempt(grid, ltoInitialGuess(vehicle, grid, vx_max), options.max_iterations);
  }
  solves.refine(grid, run);
  solves.narrowKinkAndRefine(grid, run);
  finishResult(track, file_vehicle, vehicle, options, grid, run, solves.iterations(),
               secondsSince(start), result);
  if (last) *last = LtoSolutionPoint{grid, run.solution, run.multipliers};
  return result;
}

LtoResult resolveLto(const Track& track, const VehicleParams& file_vehicle,
                     const LtoOptions& options, const LtoSolutionPoint& from) {
  const VehicleParams vehicle = checkedLtoVehicle(file_vehicle, options);
  const LtoGrid grid = gridForCar(from, vehicle, options, "resolveLto");
  checkEnergyBudget(vehicle, grid, options);
  LtoResult result = resultFor(grid, options);
  GridSolves solves(track, vehicle, options, {}, result);

  std::lock_guard<std::mutex> lock(ipoptMutex());
  const auto start = std::chrono::steady_clock::now();
  // A point that kept a budget itself (a neighbour along the budget) is near enough to solve
  // at the car's own kink at once; from any other the budget starts wide (narrowKink).
  const bool near_budget = options.energy_per_lap_kwh && from.multipliers.energy != 0.0;
  IpoptRun run;
  if (near_budget) {
    run = solves.attempt(grid, from.z, kRefinedIterationBudget, &from.multipliers,
                         GridSolves::Kink::Own);
  }
  if (!near_budget || (!converged(run.status) && !stopped(run.status))) {
    run = solves.attempt(grid, from.z, options.max_iterations, &from.multipliers);
    solves.narrowKink(grid, run);
  }
  finishResult(track, file_vehicle, vehicle, options, grid, run, solves.iterations(),
               secondsSince(start), result);
  return result;
}

LtoResult continueLto(const Track& track, const VehicleParams& file_vehicle,
                      const LtoOptions& options, const LtoSolutionPoint& from,
                      const LtoProgressCallback& progress, LtoSolutionPoint* last) {
  const VehicleParams vehicle = checkedLtoVehicle(file_vehicle, options);
  LtoGrid grid = gridForCar(from, vehicle, options, "continueLto");
  checkEnergyBudget(vehicle, grid, options);
  LtoResult result = resultFor(grid, options);
  GridSolves solves(track, vehicle, options, progress, result);
  {
    std::lock_guard<std::mutex> lock(ipoptMutex());
    const auto start = std::chrono::steady_clock::now();
    solves.where().max_grids =
        1 + (options.refine && options.scheme != LtoScheme::Euler ? options.max_refinements : 0);
    solves.onGrid(1, "start");
    const int budget = std::min(options.max_iterations, kRefinedIterationBudget);
    // A neighbour along an energy budget (a frontier's) kept its budget at the car's own kink:
    // solved there at once, its refined grids too, instead of widening the kink and narrowing
    // it again (three solves of each point: docs/lto.md "Frontiers").
    const bool near_budget = options.energy_per_lap_kwh && from.multipliers.energy != 0.0;
    IpoptRun run;
    if (near_budget) {
      run = solves.attempt(grid, from.z, budget, &from.multipliers, GridSolves::Kink::Own);
    }
    if (!near_budget || (!converged(run.status) && !stopped(run.status))) {
      run = solves.attempt(grid, from.z, budget, &from.multipliers);
    }
    if (converged(run.status) || stopped(run.status)) {
      solves.refine(grid, run);
      solves.narrowKinkAndRefine(grid, run);
      finishResult(track, file_vehicle, vehicle, options, grid, run, solves.iterations(),
                   secondsSince(start), result);
      if (last) *last = LtoSolutionPoint{grid, run.solution, run.multipliers};
      return result;
    }
  }
  // The neighbour's point led Ipopt astray (a car far from it): the cold solve decides.
  const int spent = solves.iterations();
  LtoResult cold = solveLto(track, file_vehicle, options, progress, last);
  cold.iterations += spent;
  return cold;
}

}  // namespace pitwall
