#pragma once

#include <optional>
#include <string>
#include <vector>

#include "solver/sim/car_state.hpp"
#include "solver/sim/plant_kind.hpp"

namespace pitwall {

enum class SimStatus {
  Completed,     // the requested number of laps
  OffTrack,      // a corner of the car went beyond an edge by more than the tolerance
  SolverFailed,  // too many consecutive failed control steps, or a non-finite / stopped plant
  TimeLimit,     // simulated time or wall-clock budget exhausted
  Cancelled,     // the progress callback returned false
};

// "completed" | "off_track" | "solver_failed" | "time_limit" | "cancelled".
const char* toString(SimStatus status);

// One control step: the true plant state when the controller was called, the command applied
// over the period (after saturation) and what the controller reported.
struct SimLogRow {
  double time = 0.0;  // [s]
  double s = 0.0;     // centre-line progress in [0, L) [m]
  double n = 0.0, mu = 0.0, vx = 0.0, vy = 0.0, r = 0.0, delta = 0.0, T = 0.0;
  double steer_rate = 0.0, throttle_rate = 0.0;
  double solve_time_ms = 0.0;  // wall time of Controller::control [ms]
  int qp_iterations = 0;
  double max_slack = 0.0;
  double x = 0.0, y = 0.0;  // global position [m]
};

struct OffTrackEvent {
  double time = 0.0;  // [s]
  double s = 0.0;     // centre-line progress in [0, L) [m]
  double x = 0.0, y = 0.0;
  double violation_m = 0.0;  // distance of the farthest corner beyond the edge
  bool left = false;         // which edge
};

struct SimResult {
  SimStatus status = SimStatus::TimeLimit;
  PlantKind plant = PlantKind::Model;  // the plant that was simulated
  std::string message;
  std::vector<double> lap_times_s;
  std::vector<SimLogRow> log;
  int steps = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  // Largest excess of a corner beyond an edge over the run, >= 0 [m].
  double max_track_violation_m = 0.0;
  std::optional<OffTrackEvent> off_track;
  // What the controller learnt of the car's grip while it drove (MPC-Curv's grip observer,
  // docs/mpc.md "The grip observer"), when it learns it: the grip it planned with at the end,
  // relative to the vehicle file it was given (after --adapt: the identified car's), and the
  // estimate behind it, relative to the grip it was told (MpcOptions::grip_scale).
  struct LearntGrip {
    double planned_grip_scale = 1.0;
    double estimate = 1.0;
    double information = 0.0;
    int samples = 0;
    bool determined = false;  // the estimate told the grip when the run ended (not a straight)
  };
  std::optional<LearntGrip> learnt_grip;
  // The car's true state when the run ended: where a following run takes over (the lap-2
  // pipeline's laps on a new line start from it).
  CarState final_state;
};

}  // namespace pitwall
