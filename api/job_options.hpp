#pragma once

#include <cstddef>

#include <nlohmann/json.hpp>

#include "api/worker_bounds.hpp"
#include "solver/lto/lto_options.hpp"
#include "solver/mpc/closed_loop.hpp"
#include "solver/track/track.hpp"

namespace pitwall::api {

// Job options as the API accepts them (docs/api.md), by the one table of api/job_option_table.hpp.
// normalize* validate a request's "options" object (ApiError naming "options.<key>") and return
// it with every default filled in, which is what is stored and what the worker reads back, so a
// stored job says exactly how it was solved. Options a worker within `bounds` cannot honour are
// refused: max_cpu_time_s past the time limit, a grid past the memory.
nlohmann::json normalizeLtoOptions(const nlohmann::json& options, const WorkerBounds& bounds = {});
nlohmann::json normalizeSimOptions(const nlohmann::json& options);

// A sim's request options with the controller's `model` the race line's when the request names
// none: the line was planned for that car, and the other model's controller drives it slower and
// with less margin. `lto_options` are the LTO's stored (normalized) options; one stored before
// `model` existed was solved with the paper's. The result is for normalizeSimOptions.
nlohmann::json simOptionsOnLine(const nlohmann::json& options, const nlohmann::json& lto_options);

// After normalizeLtoOptions, once the track is known: the default grid (nodes = 0) of a track of
// this length and largest |curvature| must fit the worker too. 422 exceeds_worker_limits.
void checkLtoGridFits(const nlohmann::json& normalized, double track_length_m,
                      double max_abs_curvature_per_m, const WorkerBounds& bounds);

// From normalized options. nodes = 0 means the default grid for the track and scheme;
// refinement stops at the largest grid that fits `bounds`.
LtoOptions ltoOptionsFromJson(const nlohmann::json& normalized, const Track& track,
                              const WorkerBounds& bounds = {});

// The plant vehicle (options.plant_vehicle_id) is a stored resource: the worker loads it.
using SimJobOptions = ClosedLoopOptions;
SimJobOptions simOptionsFromJson(const nlohmann::json& normalized);

}  // namespace pitwall::api
