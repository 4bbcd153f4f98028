// MPC-Curv per-step solve time in closed loop on a track (default FSG, T = 40, race line with the
// terminal bound). Prints one JSON line: solve-time median / p99 / max over the steps driven,
// QP iterations, and how the run ended (left the track, or all steps driven).
//   build/bin/bench_mpc [--horizon N] [--steps K] [--reference raceline|centerline] [TRACK]
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/lto/lto_solver.hpp"
#include "solver/mpc/mpc_curv.hpp"
#include "solver/raceline/race_line.hpp"
#include "solver/raceline/reference_path.hpp"
#include "solver/sim/plant.hpp"
#include "solver/sim/simulator.hpp"
#include "solver/sim/solve_time_stats.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/default_vehicle.hpp"

int main(int argc, char** argv) {
  using namespace pitwall;
  int horizon = 40;
  int steps = 800;
  std::string reference_kind = "raceline";
  std::string path = std::string(PITWALL_DATA_DIR) + "/tracks/amz_fssim/FSG.yaml";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--horizon" && i + 1 < argc) {
      horizon = std::atoi(argv[++i]);
    } else if (a == "--steps" && i + 1 < argc) {
      steps = std::atoi(argv[++i]);
    } else if (a == "--reference" && i + 1 < argc) {
      reference_kind = argv[++i];
    } else {
      path = a;
    }
  }
  const VehicleParams vehicle = defaultVehicle();
  const Track track = Track::fromSource(loadTrackFile(path));
  LtoOptions lto_options;
  lto_options.nodes = defaultLtoNodes(track, lto_options.scheme);
  const LtoResult lto = solveLto(track, vehicle, lto_options);
  if (!lto.solved()) {
    std::cerr << "LTO not solved: " << lto.message << "\n";
    return 1;
  }
  const RaceLine line = raceLineFromResult(lto);
  const ReferencePath reference = reference_kind == "centerline"
                                      ? ReferencePath::fromCenterline(track, line)
                                      : ReferencePath::fromRaceLine(line, track);
  MpcOptions options;
  options.horizon = horizon;
  MpcCurv mpc(vehicle, reference, options);

  const CarState start = flyingStart(line, vehicle);
  PlantState plant = plantFromCarState(track, start);
  std::vector<double> solve_ms;
  std::vector<int> qp_iterations;
  std::string ended = "steps_done";
  double t = 0.0;
  for (int k = 0; k < steps; ++k) {
    const ControlOutput out = mpc.control(carStateFromPlant(track, plant, t));
    // The first step is a cold start (several SQP iterations); report it separately.
    if (k > 0) {
      solve_ms.push_back(out.solve_time_s * 1e3);
      qp_iterations.push_back(out.iterations);
    }
    plant = stepPlant(track, vehicle, plant, out.u, options.dt, 10);
    t += options.dt;
    if (trackViolation(track, vehicle, plant) > 0.1 || !isFinite(plant) || plant.x.vx < 0.1) {
      ended = "left_track_or_stopped";
      break;
    }
  }
  std::vector<double> sorted = solve_ms;
  std::sort(sorted.begin(), sorted.end());
  nlohmann::json row = {{"track", path},
                        {"horizon", horizon},
                        {"reference", reference_kind},
                        {"steps_measured", sorted.size()},
                        {"ended", ended},
                        {"sim_time_s", t}};
  if (!sorted.empty()) {
    const SolveTimeStats stats = summarizeSolveTimes(sorted);
    row["solve_ms"] = {{"median", stats.median_ms}, {"p99", stats.p99_ms}, {"max", stats.max_ms}};
    row["deadline_misses"] = std::count_if(sorted.begin(), sorted.end(),
                                           [&](double ms) { return ms > 1e3 * options.dt; });
    std::sort(qp_iterations.begin(), qp_iterations.end());
    row["qp_iterations_median"] = qp_iterations[qp_iterations.size() / 2];
  }
  std::cout << row.dump() << std::endl;
  return 0;
}
