#include "solver/lto/lap_energy.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <sstream>

#include "solver/lto/lto_stage.hpp"
#include "solver/model/bicycle_model.hpp"
#include "solver/model/powertrain.hpp"

namespace pitwall {

LapEnergy lapEnergy(const VehicleParams& vehicle, const LtoGrid& grid,
                    const std::vector<double>& z) {
  LapEnergy e;
  double joules = 0.0;
  for (int p = 0; p < grid.pointCount(); ++p) {
    std::array<double, kStageVars> zp;
    std::copy_n(z.begin() + static_cast<std::ptrdiff_t>(p) * kStageVars, kStageVars, zp.begin());
    const State x = stageState(zp);
    const ModelForces<double> f = modelForces(vehicle, x, stageInput(zp));
    const double power = accumulatorPowerExact(vehicle, wheelDrivePower(f, x));
    joules += grid.time_weight[p] * power / progressRate(x, grid.stages[p].kappa);
    e.max_accumulator_power_kw = std::max(e.max_accumulator_power_kw, power / kWattsPerKilowatt);
  }
  e.energy_kwh = joules / kJoulesPerKwh;
  return e;
}

double minimumLapEnergyKwh(const VehicleParams& vehicle, const LtoGrid& grid) {
  double path = 0.0;
  for (int k = 0; k < grid.intervalCount(); ++k) {
    // The interval's points (its nodes and midpoint): the least 1 - n kappa among them.
    double shortest = 1.0;
    for (int j = 0; j <= grid.points_per_interval; ++j) {
      const int p = (k * grid.points_per_interval + j) % grid.pointCount();
      const StageData& d = grid.stages[static_cast<std::size_t>(p)];
      shortest = std::min({shortest, 1.0 - d.width_left * d.kappa, 1.0 + d.width_right * d.kappa});
    }
    path += grid.interval_ds[static_cast<std::size_t>(k)] * std::max(0.0, shortest);
  }
  return minimumLapEnergyKwh(vehicle, path);
}

double minimumLapEnergyKwh(const VehicleParams& vehicle, double shortest_path_m) {
  const double drag = dragCoefficientOf(vehicle, vehicle.model);
  const double force = vehicle.rolling_resistance + drag * vehicle.vx_min * vehicle.vx_min;
  return force * shortest_path_m / vehicle.drivetrain_efficiency / kJoulesPerKwh;
}

std::string kwhText(double kwh) {
  std::ostringstream out;
  out.precision(4);
  out << kwh << " kWh";
  return out.str();
}

std::string budgetBelowLeastText(double budget, double least) {
  return "the budget of " + kwhText(budget) + " per lap is below the " + kwhText(least) +
         " that the rolling resistance and drag alone take over this track's shortest path at "
         "the vehicle's minimum speed (vx_min_mps) with its drivetrain efficiency";
}

double shortestPathM(const Track& track) {
  const std::vector<double>& s = track.nodeS();
  double path = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double ds = (k + 1 < s.size() ? s[k + 1] : track.length()) - s[k];
    const double kappa = track.nodeCurvature()[k];
    const double shortest =
        std::min(1.0 - track.nodeWidthLeft()[k] * kappa, 1.0 + track.nodeWidthRight()[k] * kappa);
    path += ds * std::max(0.0, shortest);
  }
  return path;
}

}  // namespace pitwall
