#pragma once

#include <cstdint>
#include <functional>
#include <optional>

#include "solver/sim/actuator_input.hpp"
#include "solver/sim/car_state.hpp"
#include "solver/sim/plant_kind.hpp"
#include "solver/vehicle/model_kind.hpp"

namespace pitwall {

// Standard deviation of zero-mean Gaussian noise added to each field of the CarState the
// controller sees (the plant and the log keep the true state). Units as in CarState.
struct MeasurementNoise {
  double x = 0.0, y = 0.0, psi = 0.0, vx = 0.0, vy = 0.0, r = 0.0, delta = 0.0, T = 0.0;
};

enum class StartMode {
  Rest,    // s = 0, n = 0, mu = 0, v_x = 0, everything else 0: a car on the grid
  Flying,  // from SimOptions::initial_state (see flyingStart() for one from a race line)
};

struct SimOptions {
  // The plant (docs/sim.md). The library default is the paper's model; `pitwall sim` and sim jobs
  // default to `full`. With `full` the vehicle's `plant` section adds its estimation noise (root
  // sum of squares with `noise`) and latency.
  PlantKind plant = PlantKind::Model;
  // The equations of the `model` plant: the controller's own model, paper (the library default)
  // or car (`pitwall sim`'s and sim jobs' default, kDefaultModel).
  ModelKind model = ModelKind::Paper;
  // How the car takes the command: rates its ECU integrates (the paper's inputs), or the
  // controller's targets (ControlOutput::has_targets), docs/sim.md.
  ActuatorInput actuator = ActuatorInput::Rates;
  double control_period_s = 0.025;  // the paper's 25 ms (40 Hz)
  int substeps = 10;                // RK4 steps of the plant per control period
  int laps = 1;                     // stop as `completed` after this many timed laps
  double max_time_s = 300.0;        // simulated time limit -> `time_limit`
  double time_budget_s = 0.0;       // wall-clock limit for the whole run, 0 = none
  StartMode start = StartMode::Rest;
  std::optional<CarState> initial_state;  // required for Flying
  MeasurementNoise noise;
  std::uint32_t seed = 1;  // of the measurement noise (std::mt19937): runs are reproducible
  // A corner this far beyond an edge ends the run as `off_track` [m].
  double off_track_tolerance_m = 0.1;
  // More consecutive steps than this with ControlOutput::ok == false end it as `solver_failed`.
  int max_consecutive_failures = 10;
  // A car slower than min_speed_mps for stall_time_s ends the run as `solver_failed`: it
  // stands still (on the grid it may, for a moment, before it drives off).
  double min_speed_mps = 0.1;
  double stall_time_s = 5.0;
};

struct SimProgress {
  double sim_time_s = 0.0;
  int laps_completed = 0;
  double s = 0.0;           // position on the centre line, in [0, L) [m]
  double last_lap_s = 0.0;  // 0 until a lap is completed
};

// Called once per simulated second and after every completed lap; return false to cancel.
using SimProgressCallback = std::function<bool(const SimProgress&)>;

}  // namespace pitwall
