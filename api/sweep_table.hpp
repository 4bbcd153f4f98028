#pragma once

// The result of a sweep job as a table (docs/api.md "Sweeps"): one row per point of the grid, in
// point order, with its parameter values, state ("solved", "failed", or "pending" while no
// worker has stored it), lap time, the lap-time sensitivity of each swept parameter at that
// point, and the solve's figures. When the points solve with an energy budget (a frontier, or a
// sweep of or with energy_per_lap_kwh) each row also has the energy its lap used
// ("energy_per_lap_kwh") and the budget's seconds per kWh ("seconds_per_kwh", d lap time /
// d budget), and "energy_budget" is true. The same rows as JSON and as CSV. Built from the stored
// points whenever it is asked for, so a running sweep's table fills in as its points are solved.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/sweep_options.hpp"
#include "storage/records.hpp"
#include "storage/sweep_point_store.hpp"

namespace pitwall::api {

nlohmann::json sweepTableJson(const storage::JobRecord& job, const SweepSpec& spec,
                              const std::vector<storage::SweepPointRecord>& points);

// Header: point, each parameter by name, state, lap_time_s, s_per_unit of each parameter
// ("s_per_unit:mass_kg"), with a budget used:energy_per_lap_kwh and seconds_per_kwh, then
// iterations, nodes, solve_time_s, warm_start, error.
std::string sweepTableCsv(const nlohmann::json& table);

// The job's own summary once every part has finished: counts, the fastest point, the failures.
nlohmann::json sweepSummaryJson(const nlohmann::json& table);

}  // namespace pitwall::api
