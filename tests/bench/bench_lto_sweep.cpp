// A sweep's chains against cold solves (docs/lto.md "Sweeps"): the points of --param (one or
// two, KEY=FROM:TO:POINTS over vehicle fields) solved as a sweep job solves them, each chain cold
// at its first point and continueLto from each point to the next, and every point again by a
// cold solveLto of the same car. One JSON line per point (both lap times, the relative
// difference, the warm and cold solve times and grids), one summary: the chains' solve time in
// all, the cold solves' in all, the largest difference. Exit 1 when a point differs by more than
// --max-rel (default 1e-4, 0.01%) or does not solve.
//   build/bin/bench_lto_sweep [--model paper|car] [--max-rel 1e-4] --param KEY=A:B:N
//                             [--param KEY=A:B:N] [TRACK]        (default track: FSG)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/lto/lto_solver.hpp"
#include "solver/lto/sweep_plan.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/vehicle_schema.hpp"

int main(int argc, char** argv) {
  using namespace pitwall;
  LtoOptions options;
  double max_rel = 1e-4;
  std::vector<SweepAxis> axes;
  std::string track_path = std::string(PITWALL_DATA_DIR) + "/tracks/amz_fssim/FSG.yaml";
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--model" && i + 1 < argc) {
        const auto kind = parseModelKind(argv[++i]);
        if (!kind) throw std::invalid_argument("--model must be paper or car");
        options.model = *kind;
      } else if (a == "--max-rel" && i + 1 < argc) {
        max_rel = std::atof(argv[++i]);
      } else if (a == "--param" && i + 1 < argc) {
        axes.push_back(parseSweepAxis(argv[++i]));
        if (!findVehicleField(axes.back().key))
          throw std::invalid_argument("not a vehicle field: " + axes.back().key);
      } else {
        track_path = a;
      }
    }
    if (axes.empty() || axes.size() > 2) throw std::invalid_argument("one or two --param");
  } catch (const std::exception& e) {
    std::cerr << "bench_lto_sweep: " << e.what() << "\n";
    return 2;
  }
  const Track track = Track::fromSource(loadTrackFile(track_path));
  options.nodes = defaultLtoNodes(track, options.scheme);
  std::vector<int> sizes;
  for (const SweepAxis& axis : axes) sizes.push_back(static_cast<int>(axis.values.size()));
  const auto carAt = [&](int point) {
    VehicleParams car = defaultVehicle();
    const std::vector<double> values = pointValues(axes, point);
    for (std::size_t a = 0; a < axes.size(); ++a)
      findVehicleField(axes[a].key)->member(car) = values[a];
    return car;
  };
  const auto clock = [] { return std::chrono::steady_clock::now(); };
  const auto seconds = [](auto from, auto to) {
    return std::chrono::duration<double>(to - from).count();
  };
  int failures = 0;
  double worst = 0.0;
  double chain_time = 0.0;
  double cold_time = 0.0;
  int points = 0;
  const std::vector<std::vector<int>> chains = sweepChains(sizes);
  for (std::size_t c = 0; c < chains.size(); ++c) {
    LtoSolutionPoint previous;
    for (std::size_t k = 0; k < chains[c].size(); ++k) {
      const int point = chains[c][k];
      const VehicleParams car = carAt(point);
      LtoSolutionPoint here;
      const auto t0 = clock();
      const LtoResult warm = k == 0 ? solveLto(track, car, options, {}, &here)
                                    : continueLto(track, car, options, previous, {}, &here);
      const auto t1 = clock();
      const LtoResult cold = solveLto(track, car, options);
      const auto t2 = clock();
      chain_time += seconds(t0, t1);
      cold_time += seconds(t1, t2);
      ++points;
      const bool ok = warm.solved() && cold.solved();
      const double rel = ok ? std::abs(warm.lap_time_s - cold.lap_time_s) / cold.lap_time_s : 1.0;
      worst = std::max(worst, rel);
      if (!ok || rel > max_rel) ++failures;
      nlohmann::json row = {{"chain", c},
                            {"point", point},
                            {"values", pointValues(axes, point)},
                            {"warm", k > 0},
                            {"lap_time_s", warm.lap_time_s},
                            {"cold_lap_time_s", cold.lap_time_s},
                            {"relative_difference", rel},
                            {"solve_time_s", seconds(t0, t1)},
                            {"cold_solve_time_s", seconds(t1, t2)},
                            {"iterations", warm.iterations},
                            {"cold_iterations", cold.iterations},
                            {"nodes", warm.nodes},
                            {"cold_nodes", cold.nodes}};
      std::cout << row.dump() << std::endl;
      if (warm.solved()) previous = std::move(here);
    }
  }
  std::cout << nlohmann::json{{"track", track_path},
                              {"points", points},
                              {"chains", chains.size()},
                              {"chain_solve_time_s", chain_time},
                              {"cold_solve_time_s", cold_time},
                              {"max_relative_difference", worst},
                              {"failures", failures}}
                   .dump()
            << std::endl;
  return failures == 0 ? 0 : 1;
}
