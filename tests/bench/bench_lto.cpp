// LTO benchmark: solve time, iterations and lap time per track, repeated; prints one JSON line
// per track with the median and worst solve time, the grid and the consistency figure.
//   build/bin/bench_lto [--repeat K] [--nodes N] [--scheme S] [--no-refine]
//                     [--linear-solver block-chain|mumps] [--model paper|car] [TRACK ...]
// (default: FSG, the scheme's default grid, K = 5). Where the time goes inside Ipopt:
// PITWALL_IPOPT_OPTIONS_FILE with "print_timing_statistics yes" (docs/lto.md).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/lto/lto_solver.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/default_vehicle.hpp"

int main(int argc, char** argv) {
  using namespace pitwall;
  int repeat = 5;
  int nodes = 0;  // 0: the scheme's default for each track
  LtoScheme scheme = LtoScheme::HermiteSimpson;
  bool refine = true;
  LtoLinearSolver linear_solver = LtoLinearSolver::BlockChain;
  ModelKind model = LtoOptions{}.model;
  std::vector<std::string> tracks;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::atoi(argv[++i]);
    } else if (a == "--nodes" && i + 1 < argc) {
      nodes = std::atoi(argv[++i]);
    } else if (a == "--scheme" && i + 1 < argc) {
      scheme = parseLtoScheme(argv[++i]);
    } else if (a == "--linear-solver" && i + 1 < argc) {
      linear_solver = parseLtoLinearSolver(argv[++i]);
    } else if (a == "--model" && i + 1 < argc) {
      const auto kind = parseModelKind(argv[++i]);
      if (!kind) {
        std::cerr << "--model must be paper or car\n";
        return 2;
      }
      model = *kind;
    } else if (a == "--no-refine") {
      refine = false;
    } else {
      tracks.push_back(a);
    }
  }
  if (tracks.empty())
    tracks.push_back(std::string(PITWALL_DATA_DIR) + "/tracks/amz_fssim/FSG.yaml");
  const VehicleParams vehicle = defaultVehicle();
  int failures = 0;
  for (const std::string& path : tracks) {
    nlohmann::json row = {{"track", path},
                          {"scheme", toString(scheme)},
                          {"model", toString(model)},
                          {"linear_solver", toString(linear_solver)},
                          {"repeat", repeat}};
    try {
      const Track track = Track::fromSource(loadTrackFile(path));
      LtoOptions opt;
      opt.scheme = scheme;
      opt.refine = refine;
      opt.linear_solver = linear_solver;
      opt.model = model;
      opt.nodes = nodes > 0 ? nodes : defaultLtoNodes(track, scheme);
      row["initial_nodes"] = opt.nodes;
      std::vector<double> times;
      LtoResult last;
      for (int r = 0; r < repeat; ++r) {
        last = solveLto(track, vehicle, opt);
        times.push_back(last.solve_time_s);
      }
      std::sort(times.begin(), times.end());
      row["status"] = toString(last.status);
      row["lap_time_s"] = last.lap_time_s;
      row["nodes"] = last.nodes;
      row["refinements"] = last.refinements;
      row["collocation_points"] = last.collocation_points;
      row["max_path_accel_excess"] = last.max_path_accel_excess;
      row["max_path_accel_mps2"] = last.max_path_accel_mps2;
      row["iterations"] = last.iterations;
      row["linear_solver_fallbacks"] = last.linear_solver_fallbacks;
      row["solve_time_median_s"] = times[times.size() / 2];
      row["solve_time_max_s"] = times.back();
      row["solve_time_min_s"] = times.front();
      row["track_length_m"] = last.track_length_m;
      if (!last.solved()) {
        ++failures;
        row["message"] = last.message;
      }
    } catch (const std::exception& e) {
      ++failures;
      row["status"] = "error";
      row["message"] = e.what();
    }
    std::cout << row.dump() << std::endl;
  }
  return failures == 0 ? 0 : 1;
}
