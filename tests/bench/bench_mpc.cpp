// MPC-Curv per-step solve time in closed loop on a track (default FSG, T = 40, race line with the
// terminal bound, plant `full`). Prints one JSON line: solve-time median / p99 / max over every
// step driven (the first included, also on its own as first_step), QP iterations per step (median /
// p99 / max and a histogram in bins of 5), and how the run ended (the simulator's status: completed
// after --laps, time_limit after --steps).
// --race-line FILE drives a line exported by `pitwall lto` instead of solving the LTO first, so
// a profiler or `perf stat` sees the controller alone.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/lto/lto_solver.hpp"
#include "solver/mpc/mpc_curv.hpp"
#include "solver/raceline/race_line.hpp"
#include "solver/raceline/race_line_file.hpp"
#include "solver/raceline/reference_path.hpp"
#include "solver/sim/actuator_input.hpp"
#include "solver/sim/plant.hpp"
#include "solver/sim/plant_kind.hpp"
#include "solver/sim/simulator.hpp"
#include "solver/sim/solve_time_stats.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace {

constexpr const char* kUsage =
    "usage: bench_mpc [--horizon N] [--steps K] [--laps L] [--plant full|model]\n"
    "                 [--delay-steps D] [--recovery rollout|shifted] [--qp-cap N]\n"
    "                 [--qp-tol TOL] [--warm-mu MU] [--warm-slack T] [--no-warm-duals]\n"
    "                 [--split-step on|off] [--grip-observer on|off]\n"
    "                 [--reference raceline|centerline] [--race-line FILE]\n"
    "                 [--qp-kernel auto|generic|avx2] [--start flying|rest]\n"
    "                 [--actuator rates|targets] [--model paper|car] [TRACK]\n"
    "TRACK defaults to FSG; without --race-line the LTO line is solved first (default grid),\n"
    "with the same --model as the controller (and the model plant).\n";

int run(int argc, char** argv) {
  using namespace pitwall;
  int horizon = 40;
  int steps = 800;
  std::string reference_kind = "raceline";
  PlantKind plant = PlantKind::Full;
  int laps = 100;
  int delay_steps = -1;  // the plant's default
  bool shifted_recovery = MpcOptions{}.recover_from_shifted_plan;
  int qp_cap = MpcOptions{}.qp_iterations_per_step;
  OcpQpSettings qp_settings = MpcOptions{}.qp;
  std::optional<bool> split_step;  // the model's default
  std::optional<bool> grip_observer;  // the model's default
  QpKernel qp_kernel = QpKernel::Auto;
  std::string path = std::string(PITWALL_DATA_DIR) + "/tracks/amz_fssim/FSG.yaml";
  std::string race_line_path;
  bool rest = false;
  ActuatorInput actuator = ActuatorInput::Rates;
  ModelKind model = MpcOptions{}.model;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--race-line" && i + 1 < argc) {
      race_line_path = argv[++i];
    } else if (a == "--horizon" && i + 1 < argc) {
      horizon = std::atoi(argv[++i]);
    } else if (a == "--steps" && i + 1 < argc) {
      steps = std::atoi(argv[++i]);
    } else if (a == "--reference" && i + 1 < argc) {
      reference_kind = argv[++i];
    } else if (a == "--plant" && i + 1 < argc) {
      const auto kind = parsePlantKind(argv[++i]);
      if (!kind) {
        std::cerr << "--plant must be full or model\n";
        return 2;
      }
      plant = *kind;
    } else if (a == "--laps" && i + 1 < argc) {
      laps = std::atoi(argv[++i]);
    } else if (a == "--recovery" && i + 1 < argc) {
      shifted_recovery = std::string(argv[++i]) == "shifted";
    } else if (a == "--qp-cap" && i + 1 < argc) {
      qp_cap = std::atoi(argv[++i]);
    } else if (a == "--qp-tol" && i + 1 < argc) {
      const double tol = std::atof(argv[++i]);
      qp_settings.tol_stationarity = qp_settings.tol_equality = tol;
      qp_settings.tol_inequality = qp_settings.tol_complementarity = tol;
    } else if (a == "--warm-mu" && i + 1 < argc) {
      qp_settings.warm_mu = std::atof(argv[++i]);
    } else if (a == "--no-warm-duals") {
      qp_settings.warm_start_duals = false;
    } else if (a == "--split-step" && i + 1 < argc) {
      split_step = std::string(argv[++i]) == "on";
    } else if (a == "--grip-observer" && i + 1 < argc) {
      grip_observer = std::string(argv[++i]) == "on";
    } else if (a == "--warm-slack" && i + 1 < argc) {
      qp_settings.warm_slack = std::atof(argv[++i]);
    } else if (a == "--qp-kernel" && i + 1 < argc) {
      qp_kernel = parseQpKernel(argv[++i]);
    } else if (a == "--start" && i + 1 < argc) {
      rest = std::string(argv[++i]) == "rest";
    } else if (a == "--actuator" && i + 1 < argc) {
      const auto input = parseActuatorInput(argv[++i]);
      if (!input) {
        std::cerr << "--actuator must be rates or targets\n";
        return 2;
      }
      actuator = *input;
    } else if (a == "--model" && i + 1 < argc) {
      const auto kind = parseModelKind(argv[++i]);
      if (!kind) {
        std::cerr << "--model must be paper or car\n";
        return 2;
      }
      model = *kind;
    } else if (a == "--delay-steps" && i + 1 < argc) {
      delay_steps = std::atoi(argv[++i]);
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "bench_mpc: unknown option or missing value: " << a << "\n" << kUsage;
      return 2;
    } else {
      path = a;
    }
  }
  const VehicleParams vehicle = defaultVehicle();
  const Track track = Track::fromSource(loadTrackFile(path));
  RaceLine line;
  if (race_line_path.empty()) {
    LtoOptions lto_options;
    lto_options.nodes = defaultLtoNodes(track, lto_options.scheme);
    lto_options.model = model;
    const LtoResult lto = solveLto(track, vehicle, lto_options);
    if (!lto.solved()) {
      std::cerr << "LTO not solved: " << lto.message << "\n";
      return 1;
    }
    line = raceLineFromResult(lto);
  } else {
    line = loadRaceLineFile(race_line_path);
  }
  const ReferencePath reference = reference_kind == "centerline"
                                      ? ReferencePath::fromCenterline(track, line)
                                      : ReferencePath::fromRaceLine(line, track);
  MpcOptions options = plant == PlantKind::Full ? withCarSettings(MpcOptions{}) : MpcOptions{};
  options.horizon = horizon;
  if (delay_steps >= 0) options.delay_steps = delay_steps;
  options.recover_from_shifted_plan = shifted_recovery;
  options.qp_iterations_per_step = qp_cap;
  options.qp = qp_settings;
  options.qp_split_step = split_step;
  options.grip_observer = grip_observer;
  options.qp_kernel = qp_kernel;
  options.actuator = actuator;
  options.model = model;
  MpcCurv mpc(vehicle, reference, options);

  SimOptions sim;
  sim.plant = plant;
  sim.laps = laps;
  sim.max_time_s = options.dt * steps;
  sim.actuator = actuator;
  sim.model = model;
  sim.start = rest ? StartMode::Rest : StartMode::Flying;
  if (!rest) sim.initial_state = flyingStart(line, vehicle);
  const SimResult result = runSimulation(track, vehicle, mpc, sim);

  // Every step counts, the first too: the simulator lets the controller build its first plan at
  // start-up (Controller::prepare), and the first reply is as bounded as any other.
  std::vector<double> solve_ms;
  std::vector<int> qp_iterations;
  for (std::size_t k = 0; k < result.log.size(); ++k) {
    solve_ms.push_back(result.log[k].solve_time_ms);
    qp_iterations.push_back(result.log[k].qp_iterations);
  }
  nlohmann::json row = {{"track", path},
                        {"plant", toString(plant)},
                        {"model", toString(model)},
                        {"horizon", horizon},
                        {"delay_steps", options.delay_steps},
                        {"recovery", shifted_recovery ? "shifted" : "rollout"},
                        {"qp_iterations_per_step", qp_cap},
                        {"qp_kernel", qpKernelName(mpc.qpKernel())},
                        {"qp_split_step", mpc.qpSettings().split_step},
                        {"grip_observer", mpc.gripObserver() != nullptr},
                        {"start", rest ? "rest" : "flying"},
                        {"actuator", toString(actuator)},
                        {"reference", reference_kind},
                        {"steps_measured", solve_ms.size()},
                        {"status", toString(result.status)},
                        {"lap_times_s", result.lap_times_s},
                        {"sim_time_s", result.sim_time_s}};
  if (!solve_ms.empty()) {
    row["first_step"] = {{"ms", solve_ms.front()}, {"qp_iterations", qp_iterations.front()}};
    std::vector<double> sorted = solve_ms;
    std::sort(sorted.begin(), sorted.end());
    const SolveTimeStats stats = summarizeSolveTimes(sorted);
    row["solve_ms"] = {{"median", stats.median_ms}, {"p99", stats.p99_ms}, {"max", stats.max_ms}};
    row["deadline_misses"] = std::count_if(sorted.begin(), sorted.end(),
                                           [&](double ms) { return ms > 1e3 * options.dt; });
    std::sort(qp_iterations.begin(), qp_iterations.end());
    const auto rank = [&](double q) {
      const auto i =
          static_cast<std::size_t>(std::ceil(q * static_cast<double>(qp_iterations.size())));
      return qp_iterations[std::min(qp_iterations.size() - 1, i == 0 ? 0 : i - 1)];
    };
    row["qp_iterations"] = {
        {"median", rank(0.5)},
        {"p99", rank(0.99)},
        {"max", qp_iterations.back()},
        {"total", std::accumulate(qp_iterations.begin(), qp_iterations.end(), 0)}};
    // Steps per bin of 5 QP iterations (summed over the step's SQP iterations).
    nlohmann::json histogram = nlohmann::json::object();
    for (int bin = 0; bin <= qp_iterations.back() / 5; ++bin) {
      const int lo = 5 * bin, hi = lo + 4;
      const auto count = std::count_if(qp_iterations.begin(), qp_iterations.end(),
                                       [&](int it) { return it >= lo && it <= hi; });
      if (count > 0) histogram[std::to_string(lo) + "-" + std::to_string(hi)] = count;
    }
    row["qp_iterations_histogram"] = histogram;
    // The five slowest steps: whether the worst case is work (QP iterations) or the machine.
    std::vector<std::size_t> order(solve_ms.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    const std::size_t shown = std::min<std::size_t>(5, order.size());
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(shown),
                      order.end(),
                      [&](std::size_t a, std::size_t b) { return solve_ms[a] > solve_ms[b]; });
    nlohmann::json slowest = nlohmann::json::array();
    for (std::size_t i = 0; i < shown; ++i) {
      const std::size_t k = order[i];  // the log's index
      slowest.push_back({{"step", k},
                         {"ms", result.log[k].solve_time_ms},
                         {"qp_iterations", result.log[k].qp_iterations}});
    }
    row["slowest_steps"] = slowest;
  }
  std::cout << row.dump() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "bench_mpc: " << e.what() << "\n";
    return 1;
  }
}
