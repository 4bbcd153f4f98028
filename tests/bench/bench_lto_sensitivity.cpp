// Lap-time sensitivities against central finite differences of re-solves (docs/lto.md,
// "Sensitivities"): per track one solve with its sensitivities, then for every parameter that
// enters the model two re-solves at p (1 +- step) on the solve's last grid, warm-started from its
// solution at a tight tolerance (resolveLto). Prints one JSON line per parameter and one per
// track with the sensitivities' cost against the solve.
//   build/bin/bench_lto_sensitivity [--model paper|car] [--step 0.01] [--tol 1e-10]
//                                   [--nominal-tol T (the solve the values come from)]
//                                   [--param KEY]... [TRACK ...]
// (default: FSG, every parameter that enters the model). Checked: |value - fd| <= 2% of |fd|, or
// <= 1e-4 s on the effect of 1%. "fd_objective" is the same difference of the objective (lap time
// + regulariser): the envelope theorem's own quantity; fd_lap - fd_objective is the
// regulariser's share. "forward_*" and "backward_*" are the one-sided differences against the
// nominal car re-solved at the same tolerance.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/lto/lto_solver.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/vehicle_schema.hpp"

int main(int argc, char** argv) {
  using namespace pitwall;
  ModelKind model = LtoOptions{}.model;
  double step = 0.01;
  double tolerance = 1e-10;
  double nominal_tolerance = 0.0;  // 0: the default solve's (LtoOptions::tolerance)
  std::vector<std::string> only;
  std::vector<std::string> tracks;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--model" && i + 1 < argc) {
      const auto kind = parseModelKind(argv[++i]);
      if (!kind) {
        std::cerr << "--model must be paper or car\n";
        return 2;
      }
      model = *kind;
    } else if (a == "--step" && i + 1 < argc) {
      step = std::atof(argv[++i]);
    } else if (a == "--tol" && i + 1 < argc) {
      tolerance = std::atof(argv[++i]);
    } else if (a == "--nominal-tol" && i + 1 < argc) {
      nominal_tolerance = std::atof(argv[++i]);
    } else if (a == "--param" && i + 1 < argc) {
      only.emplace_back(argv[++i]);
    } else {
      tracks.push_back(a);
    }
  }
  if (tracks.empty())
    tracks.push_back(std::string(PITWALL_DATA_DIR) + "/tracks/amz_fssim/FSG.yaml");
  const VehicleParams vehicle = defaultVehicle();
  int failures = 0;
  for (const std::string& path : tracks) {
    nlohmann::json summary = {{"track", path}, {"model", toString(model)}, {"step", step}};
    try {
      const Track track = Track::fromSource(loadTrackFile(path));
      LtoOptions options;
      options.model = model;
      options.nodes = defaultLtoNodes(track, options.scheme);
      if (nominal_tolerance > 0.0) options.tolerance = nominal_tolerance;
      LtoSolutionPoint nominal_point;
      const LtoResult nominal = solveLto(track, vehicle, options, {}, &nominal_point);
      summary["status"] = toString(nominal.status);
      summary["lap_time_s"] = nominal.lap_time_s;
      summary["objective"] = nominal.objective;
      summary["solve_time_s"] = nominal.solve_time_s;
      summary["sensitivity_time_s"] = nominal.sensitivities.compute_time_s;
      summary["sensitivity_cost"] = nominal.sensitivities.compute_time_s / nominal.solve_time_s;
      summary["not_in_model"] = nominal.sensitivities.not_in_model;
      summary["regularization_removed"] = nominal.sensitivities.regularization_removed;
      summary["adjoint_delta_x"] = nominal.sensitivities.adjoint_delta_x;
      summary["adjoint_delta_c"] = nominal.sensitivities.adjoint_delta_c;
      summary["adjoint_refinements"] = nominal.sensitivities.adjoint_refinements;
      summary["adjoint_residual"] = nominal.sensitivities.adjoint_residual;
      if (!nominal.solved()) {
        ++failures;
        std::cout << summary.dump() << std::endl;
        continue;
      }
      LtoOptions check = options;
      check.sensitivities = false;
      check.tolerance = tolerance;
      // The reference: the nominal car re-solved at the check's tolerance on the same grid.
      const LtoResult centre = resolveLto(track, vehicle, check, nominal_point);
      summary["centre_lap_time_s"] = centre.lap_time_s;
      int checked = 0;
      int passed = 0;
      for (const ParameterSensitivity& s : nominal.sensitivities.parameters) {
        if (!only.empty() && std::find(only.begin(), only.end(), s.key) == only.end()) continue;
        if (!s.seconds_per_percent) continue;  // a parameter at 0 has no 1%
        const VehicleField* field = findVehicleField(s.key);
        nlohmann::json row = {
            {"track", path},
            {"param", s.key},
            {"value", s.value},
            {"s_per_percent", *s.seconds_per_percent},
            {"objective_s_per_percent", s.objective_seconds_per_unit * s.value / 100.0}};
        double lap[2] = {0.0, 0.0};
        double objective[2] = {0.0, 0.0};
        bool ok = true;
        for (int side = 0; side < 2; ++side) {
          VehicleParams car = vehicle;
          field->member(car) = s.value * (1.0 + (side == 0 ? step : -step));
          const LtoResult r = resolveLto(track, car, check, nominal_point);
          ok = ok && r.solved();
          lap[side] = r.lap_time_s;
          objective[side] = r.objective;
        }
        // The effect of 1% from the difference over 2 step.
        const double scale = 0.01 / (2.0 * step);
        const double fd = (lap[0] - lap[1]) * scale;
        const double fd_objective = (objective[0] - objective[1]) * scale;
        const double error = std::abs(*s.seconds_per_percent - fd);
        const bool pass = ok && (error <= 0.02 * std::abs(fd) || error <= 1e-4);
        row["fd_s_per_percent"] = fd;
        row["fd_objective_s_per_percent"] = fd_objective;
        // One-sided differences: where they part as the step shrinks, the optimal lap has a kink
        // at p (an inequality's active set changes there) and the central one is their mean.
        const double one_side = 0.01 / step;
        row["forward_s_per_percent"] = (lap[0] - centre.lap_time_s) * one_side;
        row["backward_s_per_percent"] = (centre.lap_time_s - lap[1]) * one_side;
        row["forward_objective_s_per_percent"] = (objective[0] - centre.objective) * one_side;
        row["backward_objective_s_per_percent"] = (centre.objective - objective[1]) * one_side;
        row["relative_error"] = fd != 0.0 ? error / std::abs(fd) : error;
        row["absolute_error_s"] = error;
        row["resolves_solved"] = ok;
        row["pass"] = pass;
        ++checked;
        passed += pass ? 1 : 0;
        std::cout << row.dump() << std::endl;
      }
      summary["checked"] = checked;
      summary["passed"] = passed;
      if (passed != checked) ++failures;
    } catch (const std::exception& e) {
      ++failures;
      summary["status"] = "error";
      summary["message"] = e.what();
    }
    std::cout << summary.dump() << std::endl;
  }
  return failures == 0 ? 0 : 1;
}
