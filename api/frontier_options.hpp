#pragma once

// The options of a frontier job (docs/api.md "Frontiers"): the lap-time-versus-energy frontier is
// a sweep of the LTO option energy_per_lap_kwh (sweep_options.hpp) over
// "energy": {"from", "to", "points"}, beside the LTO options every point is solved with. What is
// stored is the sweep's options, so a frontier runs, streams and is tabled as a sweep does.
// Refused here with a 400 naming the field: a range that does not rise (from < to), too many
// points, a budget of its own in the options, and a least budget below what any lap of the track
// can take.

#include <optional>

#include <nlohmann/json.hpp>

#include "api/worker_bounds.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall::api {

// The swept parameter of a frontier: the LTO option, by the name the table's rows carry.
inline constexpr const char* kFrontierParameter = "energy_per_lap_kwh";

// At most this many budgets: a frontier is one line; 51 points resolve its bend finer than the
// solves' own accuracy at FS budgets.
inline constexpr int kMaxFrontierPoints = 51;

// `shortest_path_m`: the track's fact (lap_energy.hpp shortestPathM); without it the least
// budget is checked by the worker only.
nlohmann::json normalizeFrontierOptions(const nlohmann::json& options, const VehicleParams& vehicle,
                                        const WorkerBounds& bounds,
                                        std::optional<double> shortest_path_m);

}  // namespace pitwall::api
