#pragma once

// The accumulator energy of an LTO lap (docs/lto.md "Power and energy"): what a solution takes,
// and the least any lap of the track can take, against which a budget is checked before a solve.

#include <vector>

#include "solver/lto/lto_grid.hpp"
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

}  // namespace pitwall
