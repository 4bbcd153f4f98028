#include "solver/lto/lto_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include "solver/lto/lto_initial_guess.hpp"
#include "solver/lto/lto_nlp.hpp"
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
      return "Ipopt failed: " + ipopt_name;
  }
  return ipopt_name;
}

double wrapAngle(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

// Fills the per-node race line and the quality figures from the solution vector.
void describeSolution(const Track& track, const VehicleParams& p, const LtoGrid& grid,
                      const std::vector<double>& z, LtoResult& result) {
  const int count = grid.stageCount();
  result.points.assign(count, RaceLinePoint{});
  double time = 0.0;
  double objective = 0.0;
  for (int k = 0; k < count; ++k) {
    std::array<double, kStageVars> zk;
    for (int i = 0; i < kStageVars; ++i) zk[i] = z[k * kStageVars + i];
    const StageData& d = grid.stages[k];
    const auto out = evaluateStage(p, zk, d, grid.ds);
    const State x = stageState(zk);
    const Input u = stageInput(zk);
    RaceLinePoint& pt = result.points[k];
    pt.s = grid.s[k];
    pt.n = x.n;
    pt.mu = x.mu;
    pt.vx = x.vx;
    pt.vy = x.vy;
    pt.r = x.r;
    pt.delta = x.delta;
    pt.T = x.T;
    pt.steer_rate = u.steer_rate;
    pt.throttle_rate = u.throttle_rate;
    pt.time = time;
    time += grid.ds / progressRate(x, d.kappa);
    objective += out.cost;
    const Eigen::Vector2d xy = track.toCartesian(pt.s, x.n);
    pt.x = xy.x();
    pt.y = xy.y();
    bodyAccelerations(p, x, pt.ax, pt.ay);

    const auto upper = stageInequalityUpperBounds(d);
    for (int i = 0; i < kTrackConstraints; ++i) {
      result.max_track_violation_m =
          std::max(result.max_track_violation_m, out.inequalities[i] - upper[i]);
    }
    for (int i = kTrackConstraints; i < kStageInequalities; ++i) {
      result.max_friction_violation =
          std::max(result.max_friction_violation, out.inequalities[i] - upper[i]);
    }
    const int next = (k + 1) % count;
    for (int i = 0; i < State::kSize; ++i) {
      const double defect = std::abs(z[next * kStageVars + i] - zk[i] - out.step[i]);
      result.max_defect = std::max(result.max_defect, defect);
      if (next == 0) result.max_periodicity_error = std::max(result.max_periodicity_error, defect);
    }
  }
  result.lap_time_s = time;
  result.objective = objective;

  // Geometry of the driven line from its own points (periodic central differences).
  double s_line = 0.0;
  for (int k = 0; k < count; ++k) {
    RaceLinePoint& pt = result.points[k];
    const RaceLinePoint& prev = result.points[(k + count - 1) % count];
    const RaceLinePoint& next = result.points[(k + 1) % count];
    const double dx = next.x - prev.x;
    const double dy = next.y - prev.y;
    pt.psi = std::atan2(dy, dx);
    const double h1 = std::hypot(pt.x - prev.x, pt.y - prev.y);
    const double h2 = std::hypot(next.x - pt.x, next.y - pt.y);
    const double turn = wrapAngle(std::atan2(next.y - pt.y, next.x - pt.x) -
                                  std::atan2(pt.y - prev.y, pt.x - prev.x));
    pt.kappa = (h1 + h2) > 0.0 ? 2.0 * turn / (h1 + h2) : 0.0;
    pt.s_line = s_line;
    s_line += h2;
  }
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

double ltoSpeedLimit(const VehicleParams& vehicle, const LtoOptions& options) {
  return options.vx_max ? std::min(*options.vx_max, vehicle.vx_max) : vehicle.vx_max;
}

namespace {

struct IpoptRun {
  Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
  int iterations = 0;
  std::vector<double> solution;
};

// One Ipopt solve of the LTO on `grid` from `guess`. Progress iterations are reported with
// `iteration_offset` added, so a multi-grid solve reports one increasing sequence.
IpoptRun runIpopt(const VehicleParams& vehicle, const LtoGrid& grid, double vx_max,
                  std::vector<double> guess, const LtoOptions& options,
                  const LtoProgressCallback& progress, int iteration_offset, int max_iterations) {
  LtoProgressCallback shifted;
  if (progress) {
    shifted = [&progress, iteration_offset](const LtoProgress& p) {
      LtoProgress q = p;
      q.iteration += iteration_offset;
      return progress(q);
    };
  }
  // Ipopt owns its TNLP through an intrusive SmartPtr, which must be handed a new'd object.
  Ipopt::SmartPtr<LtoNlp> nlp = new LtoNlp(vehicle, grid, vx_max, std::move(guess), shifted);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto opts = app->Options();
  opts->SetIntegerValue("print_level", options.print_level);
  opts->SetStringValue("sb", "yes");
  opts->SetStringValue("linear_solver", "mumps");
  opts->SetStringValue("mu_strategy", "adaptive");
  // QAMD ordering and a tight MUMPS workspace: Ipopt's default (1000% extra) made every
  // factorisation allocate and clear far more memory than the banded KKT system needs; Ipopt
  // grows it again by itself if MUMPS runs short (docs/lto.md).
  opts->SetIntegerValue("mumps_pivot_order", 6);
  opts->SetIntegerValue("mumps_mem_percent", 10);
  opts->SetNumericValue("tol", options.tolerance);
  opts->SetNumericValue("constr_viol_tol", 1e-6);
  opts->SetNumericValue("acceptable_tol", 1e-4);
  opts->SetNumericValue("acceptable_constr_viol_tol", 1e-5);
  opts->SetIntegerValue("max_iter", max_iterations);
  opts->SetNumericValue("max_cpu_time", options.max_cpu_time_s);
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
  if (nlp->finalized()) run.solution = nlp->solution();
  return run;
}

// Periodic linear interpolation of stage variables from a coarse grid onto a fine one.
std::vector<double> interpolateStages(const LtoGrid& coarse, const std::vector<double>& zc,
                                      const LtoGrid& fine) {
  const int nc = coarse.stageCount();
  std::vector<double> z(static_cast<size_t>(fine.stageCount()) * kStageVars);
  for (int k = 0; k < fine.stageCount(); ++k) {
    const double pos = fine.s[k] / coarse.ds;
    const int j = std::min(static_cast<int>(pos), nc - 1);
    const double t = pos - j;
    const int next = (j + 1) % nc;
    for (int i = 0; i < kStageVars; ++i) {
      z[k * kStageVars + i] = (1.0 - t) * zc[j * kStageVars + i] + t * zc[next * kStageVars + i];
    }
  }
  return z;
}

bool stopped(Ipopt::ApplicationReturnStatus s) {
  return s == Ipopt::User_Requested_Stop || s == Ipopt::Maximum_CpuTime_Exceeded;
}

bool converged(Ipopt::ApplicationReturnStatus s) {
  return s == Ipopt::Solve_Succeeded || s == Ipopt::Solved_To_Acceptable_Level;
}

constexpr int kCoarseNodes = 250;
// The coarse grid must still be a stable forward-Euler discretisation (lto_options.hpp):
// steps of at most 2.5 m, so an F1 circuit's coarse grid has ~1600 nodes, not 250.
constexpr double kMaxCoarseNodeSpacing = 2.5;

int coarseNodes(double length) {
  return std::max(kCoarseNodes, static_cast<int>(std::ceil(length / kMaxCoarseNodeSpacing)) - 1);
}
constexpr int kDirectIterationBudget = 100;

}  // namespace

LtoResult solveLto(const Track& track, const VehicleParams& vehicle, const LtoOptions& options,
                   const LtoProgressCallback& progress) {
  if (options.vx_max && !(*options.vx_max > vehicle.vx_min)) {
    throw std::invalid_argument("vmax must exceed the vehicle's vx_min of " +
                                std::to_string(vehicle.vx_min) + " m/s");
  }
  if (options.max_iterations < 1) throw std::invalid_argument("max_iterations must be >= 1");
  const LtoGrid grid = makeLtoGrid(track, options.nodes);
  const double vx_max = ltoSpeedLimit(vehicle, options);

  LtoResult result;
  result.nodes = options.nodes;
  result.track_length_m = grid.length;
  result.ds_m = grid.ds;

  std::lock_guard<std::mutex> lock(ipoptMutex());
  const auto start = std::chrono::steady_clock::now();
  IpoptRun run;
  int iterations = 0;  // Ipopt iterations over all attempts
  int offset = 0;      // next progress iteration number (each attempt also reports its iterate 0)
  auto attempt = [&](const LtoGrid& g, std::vector<double> guess, int max_iter) {
    IpoptRun r =
        runIpopt(vehicle, g, vx_max, std::move(guess), options, progress, offset, max_iter);
    iterations += r.iterations;
    offset += r.iterations + 1;
    return r;
  };
  // Direct solve from the quasi-steady-state guess: enough for most tracks. When it does not
  // converge within a short budget (Ipopt sometimes strays on fine grids: an early long step
  // into high infeasibility), solve a coarse grid first and start the fine grid from it.
  const int coarse_nodes = coarseNodes(grid.length);
  const bool can_refine = options.nodes > 2 * coarse_nodes;
  const int direct_budget = can_refine ? std::min(options.max_iterations, kDirectIterationBudget)
                                       : options.max_iterations;
  run = attempt(grid, ltoInitialGuess(vehicle, grid, vx_max), direct_budget);
  const bool retry = can_refine && !converged(run.status) && !stopped(run.status) &&
                     options.max_iterations > direct_budget;
  if (retry) {
    const LtoGrid coarse = makeLtoGrid(track, coarse_nodes);
    const IpoptRun first =
        attempt(coarse, ltoInitialGuess(vehicle, coarse, vx_max), options.max_iterations);
    if (converged(first.status)) {
      run = attempt(grid, interpolateStages(coarse, first.solution, grid), options.max_iterations);
    } else if (stopped(first.status)) {
      run = first;
    } else {
      run = attempt(grid, ltoInitialGuess(vehicle, grid, vx_max), options.max_iterations);
    }
  }
  result.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.iterations = iterations;
  result.ipopt_status = ipoptReturnName(run.status);
  result.status = statusFor(run.status);
  result.message = messageFor(result.status, result.ipopt_status, options);

  if (run.solution.size() == grid.s.size() * kStageVars) {
    describeSolution(track, vehicle, grid, run.solution, result);
  }
  if (result.status == LtoStatus::Solved) {
    // Ipopt's acceptable level is a looser test; never hand out a line that breaks the model.
    bool finite = std::isfinite(result.lap_time_s);
    for (const RaceLinePoint& pt : result.points) finite = finite && std::isfinite(pt.x + pt.vx);
    if (!finite || result.max_track_violation_m > 1e-3 || result.max_defect > 1e-3 ||
        result.max_friction_violation > 1e-3) {
      result.status = LtoStatus::Failed;
      result.message = "the solution Ipopt returned violates the model (track " +
                       std::to_string(result.max_track_violation_m) + " m, defect " +
                       std::to_string(result.max_defect) + ", friction " +
                       std::to_string(result.max_friction_violation) + ")";
    }
  }
  return result;
}

}  // namespace pitwall
