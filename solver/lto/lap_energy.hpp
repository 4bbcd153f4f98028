#pragma once

// The accumulator energy of an LTO lap (docs/lto.md "Power and energy"): what a solution takes,
// and the least any lap of the track can take, against which a budget is checked before a solve.

#include <string>
#include <vector>

#include "solver/lto/lto_grid.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

struct LapEnergy {
  double energy_kwh = 0.0;                // the exact P_acc (powertrain.hpp) integrated over the lap
  double max_accumulator_power_kw = 0.0;  // the largest P_acc at a collocation point
};

// The energy of the solution z (points stacked, kStageVars each) on `grid` for the LTO's car.
LapEnergy lapEnergy(const VehicleParams& vehicle, const LtoGrid& grid, const std::vector<double>& z);

// A lower bound on the energy of any lap on `grid` [kWh]: the rolling resistance and drag at the
// minimum speed over the shortest path the corridor allows, (C_r0 + c_drag v_min^2) *
// sum_k Delta s_k min_n (1 - n kappa), over the drivetrain efficiency. Over a periodic lap the
// kinetic energy returns, so the accumulator supplies at least the losses / eta (regeneration
// returns braking energy that was first drawn at 1/eta >= 1 > eta_r).
double minimumLapEnergyKwh(const VehicleParams& vehicle, const LtoGrid& grid);

// "0.05 kWh": a budget or an energy as messages give it.
std::string kwhText(double kwh);

// Why `budget` is refused against the bound `least` [kWh], in words.
std::string budgetBelowLeastText(double budget, double least);

// The same bound for a path of `shortest_path_m` [kWh].
double minimumLapEnergyKwh(const VehicleParams& vehicle, double shortest_path_m);

// The shortest path between the track's own edges, sum_k Delta s_k min(1 - N_L kappa,
// 1 + N_R kappa) over its nodes [m]: no longer than the path a car's corridor (narrower than the
// track) allows, so the bound it gives is never above the grid's. Stored with the track's
// facts, so a job is checked against it without building the track again.
double shortestPathM(const Track& track);

}  // namespace pitwall
