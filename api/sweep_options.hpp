#pragma once

// The options of a sweep job (docs/api.md "Sweeps"): one or two parameters, each a vehicle field
// (a dotted path of the vehicle file, "tire_front.D") or a numeric LTO option ("tolerance";
// "options.vx_max_mps" where a vehicle field has the option's name), over a linspace; the LTO options every point is solved with. Everything a worker could refuse
// is refused here, before anything is queued: an unknown name (400, naming the nearest key), a
// value outside the vehicle schema's range or the option's (400, naming the range), too many
// points (400, naming the limit).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/worker_bounds.hpp"
#include "solver/lto/sweep_plan.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall::api {

// At most this many points in one sweep (20 x 20): each point stores its race line (~100 kB on
// an FS track), and the sweep's parts count in the client's queue share.
inline constexpr int kMaxSweepPoints = 400;

struct SweepParameter {
  SweepAxis axis;
  bool vehicle_field = true;  // false: an LTO option
  std::string unit;
};

struct SweepSpec {
  std::vector<SweepParameter> parameters;
  nlohmann::json lto_options;  // normalized
  std::vector<int> sizes() const;
  int points() const;
};

// Validates a request's options against the job's car and returns what is stored: the LTO
// options every point is solved with (normalized, as an LTO job's), and
// "params": [{"name", "from", "to", "points", "kind": "vehicle"|"lto_option", "unit"}].
nlohmann::json normalizeSweepOptions(const nlohmann::json& options, const VehicleParams& vehicle,
                                     const WorkerBounds& bounds);

// From stored (normalized) options.
SweepSpec sweepSpecFromJson(const nlohmann::json& normalized);

// The car and the LTO options of one point: `vehicle` and spec.lto_options with the point's
// values put in.
void applySweepPoint(const SweepSpec& spec, int point, VehicleParams& vehicle,
                     nlohmann::json& lto_options);

// {"mass_kg": 150, ...}: the point's values by parameter name.
nlohmann::json sweepPointValues(const SweepSpec& spec, int point);

}  // namespace pitwall::api
