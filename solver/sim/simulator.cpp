#include "solver/sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "solver/sim/lap_timer.hpp"
#include "solver/sim/measurement_delay.hpp"
#include "solver/sim/measurement_noise_source.hpp"
#include "solver/sim/plant.hpp"
#include "solver/sim/sim_plant.hpp"
#include "solver/track/periodic_coordinate.hpp"

namespace pitwall {
namespace {

using Clock = std::chrono::steady_clock;

// The log is reserved up front so the loop does not reallocate; a huge max_time must not
// reserve gigabytes, beyond this the vector grows normally.
constexpr std::size_t kMaxReservedRows = 1'000'000;

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

void checkOptions(const SimOptions& o) {
  if (!(o.control_period_s > 0.0) || o.substeps < 1 || o.laps < 1 || !(o.max_time_s > 0.0) ||
      o.time_budget_s < 0.0 || !(o.off_track_tolerance_m >= 0.0) ||
      o.max_consecutive_failures < 0 || !(o.stall_time_s > 0.0)) {
    throw std::invalid_argument(
        "simulation options: control period, substeps, laps, max time and stall time must be "
        "positive, time budget, off-track tolerance and failure count non-negative");
  }
  if (o.start == StartMode::Flying && !o.initial_state) {
    throw std::invalid_argument("a flying start needs SimOptions::initial_state");
  }
}

PlantState initialState(const Track& track, const SimOptions& o) {
  if (o.start == StartMode::Flying) return plantFromCarState(track, *o.initial_state);
  return PlantState{};  // at rest on the start line
}

// What the car receives of a control step, or nullopt when the step gives it nothing usable (a
// non-finite value, or no targets for an actuator that takes targets).
std::optional<ActuatorCommand> actuatorCommand(const VehicleParams& p, const SimOptions& o,
                                               const ControlOutput& out) {
  if (!std::isfinite(out.u.steer_rate) || !std::isfinite(out.u.throttle_rate)) return std::nullopt;
  ActuatorCommand c;
  c.rates = saturateInputRates(p, out.u);
  if (o.actuator == ActuatorInput::Targets) {
    if (!out.has_targets || !std::isfinite(out.delta_target) || !std::isfinite(out.T_target)) {
      return std::nullopt;
    }
    c.delta_target = std::clamp(out.delta_target, -p.steering_max, p.steering_max);
    c.T_target = std::clamp(out.T_target, p.throttle_min, p.throttle_max);
  }
  return c;
}

// Zero rates, and the angle and command the car reports as targets: the actuators hold still.
ActuatorCommand holdingCommand(const CarState& sensed) {
  ActuatorCommand c;
  c.delta_target = sensed.delta;
  c.T_target = sensed.T;
  return c;
}

SimLogRow logRow(const Track& track, const PlantState& state, const CarState& truth, double time,
                 const Input& applied, const ControlOutput& out, double solve_s) {
  SimLogRow row;
  row.time = time;
  row.s = wrapPeriodic(state.s, track.length());
  row.n = state.x.n;
  row.mu = state.x.mu;
  row.vx = state.x.vx;
  row.vy = state.x.vy;
  row.r = state.x.r;
  row.delta = state.x.delta;
  row.T = state.x.T;
  row.steer_rate = applied.steer_rate;
  row.throttle_rate = applied.throttle_rate;
  row.solve_time_ms = 1e3 * solve_s;
  row.qp_iterations = out.iterations;
  row.max_slack = out.max_slack;
  row.x = truth.x;
  row.y = truth.y;
  return row;
}

// The noise the controller's measurements carry: the options' plus, on the full plant, the
// vehicle's estimation noise (independent sources: root sum of squares).
MeasurementNoise effectiveNoise(const SimOptions& o, const VehicleParams& plant) {
  MeasurementNoise n = o.noise;
  if (o.plant != PlantKind::Full) return n;
  const PlantParams& e = plant.plant;
  const auto add = [](double& a, double b) { a = std::hypot(a, b); };
  add(n.x, e.position_noise);
  add(n.y, e.position_noise);
  add(n.psi, e.heading_noise);
  add(n.vx, e.speed_noise);
  add(n.vy, e.speed_noise);
  add(n.r, e.yaw_rate_noise);
  return n;
}

double effectiveLatency(const SimOptions& o, const VehicleParams& plant) {
  return o.plant == PlantKind::Full ? plant.plant.estimation_latency : 0.0;
}

// The run state that the checks after each substep update.
class Run {
 public:
  Run(const Track& track, const VehicleParams& plant, const SimOptions& options,
      const PlantState& start)
      : track_(track),
        plant_(plant),
        options_(options),
        h_(options.control_period_s / options.substeps),
        car_(makeSimPlant(
            {options.plant, options.model, options.actuator, h_, options.control_period_s}, track,
            plant, start)),
        delay_(effectiveLatency(options, plant), h_),
        laps_(track.length(), start.s, 0.0) {
    delay_.reset(car_->sensed(0.0));
  }

  // Integrates one control period; false when the run ended (result_.status set).
  bool advance(const ActuatorCommand& command, SimResult& result) {
    car_->command(command);
    for (int k = 0; k < options_.substeps; ++k) {
      const PlantState before = car_->state();
      const double t0 = time_;
      car_->substep();
      const PlantState& state = car_->state();
      // Counted, not accumulated, so 40 periods of 25 ms end at exactly 1 s.
      ++substeps_done_;
      time_ = static_cast<double>(substeps_done_) * h_;
      delay_.push(car_->sensed(time_));
      if (!isFinite(state)) {
        return end(result, SimStatus::SolverFailed,
                   "the plant state became non-finite at t = " + std::to_string(time_) + " s");
      }
      if (state.x.vx >= options_.min_speed_mps) {
        moving_since_ = time_;
      } else if (time_ - moving_since_ > options_.stall_time_s + 1e-9) {
        return end(result, SimStatus::SolverFailed,
                   "the car stood still (v_x = " + std::to_string(state.x.vx) +
                       " m/s at s = " + std::to_string(wrapPeriodic(state.s, track_.length())) +
                       " m) for " + std::to_string(options_.stall_time_s) + " s");
      }
      bool left = false;
      const double violation = trackViolation(track_, plant_, state, &left);
      result.max_track_violation_m = std::max(result.max_track_violation_m, violation);
      if (violation > options_.off_track_tolerance_m) {
        const CarState pose = carStateFromPlant(track_, state, time_);
        OffTrackEvent event{time_, wrapPeriodic(state.s, track_.length()), pose.x, pose.y, violation, left};
        result.off_track = event;
        return end(result, SimStatus::OffTrack,
                   "off track at t = " + std::to_string(time_) + " s, s = " +
                       std::to_string(event.s) + " m (" + std::to_string(pose.x) + ", " +
                       std::to_string(pose.y) + "): a corner is " + std::to_string(violation) +
                       " m beyond the " + (left ? "left" : "right") + " edge");
      }
      if (const auto lap = laps_.update(t0, before.s, time_, state.s)) {
        result.lap_times_s.push_back(*lap);
        lap_completed_ = true;
        if (laps_.lapsCompleted() >= options_.laps) {
          return end(result, SimStatus::Completed,
                     std::to_string(laps_.lapsCompleted()) + " laps completed");
        }
      }
    }
    return true;
  }

  bool end(SimResult& result, SimStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.final_state = truth();
    return false;
  }

  // Due after a completed lap or a new simulated second.
  bool progressDue() {
    const bool second_passed = time_ >= next_progress_time_ - 1e-9;
    const bool due = lap_completed_ || second_passed;
    if (second_passed) next_progress_time_ = std::floor(time_ + 1e-9) + 1.0;
    lap_completed_ = false;
    return due;
  }

  const PlantState& state() const { return car_->state(); }
  // What the state estimator hands the controller now (before noise).
  const CarState& estimate() const { return delay_.delayed(); }
  // The car's true state as its sensors see it (for the log).
  CarState truth() const { return car_->sensed(time_); }
  double time() const { return time_; }
  int lapsCompleted() const { return laps_.lapsCompleted(); }

 private:
  const Track& track_;
  const VehicleParams& plant_;
  const SimOptions& options_;
  double h_;
  std::unique_ptr<SimPlant> car_;
  MeasurementDelay delay_;
  LapTimer laps_;
  double time_ = 0.0;
  long substeps_done_ = 0;
  double moving_since_ = 0.0;  // the last time v_x was at least min_speed_mps
  double next_progress_time_ = 1.0;
  bool lap_completed_ = false;
};

}  // namespace

const char* toString(SimStatus status) {
  switch (status) {
    case SimStatus::Completed:
      return "completed";
    case SimStatus::OffTrack:
      return "off_track";
    case SimStatus::SolverFailed:
      return "solver_failed";
    case SimStatus::TimeLimit:
      return "time_limit";
    case SimStatus::Cancelled:
      return "cancelled";
  }
  return "solver_failed";
}

SimResult runSimulation(const Track& track, const VehicleParams& plant, Controller& controller,
                        const SimOptions& options, const SimProgressCallback& progress) {
  checkOptions(options);
  const Clock::time_point wall_start = Clock::now();
  SimResult result;
  result.plant = options.plant;
  const auto max_steps =
      static_cast<std::size_t>(std::ceil(options.max_time_s / options.control_period_s)) + 1;
  result.log.reserve(std::min(max_steps, kMaxReservedRows));
  result.lap_times_s.reserve(static_cast<std::size_t>(options.laps));

  const PlantState start = initialState(track, options);
  Run run(track, plant, options, start);
  MeasurementNoiseSource noise(effectiveNoise(options, plant), options.seed);
  controller.reset();
  int consecutive_failures = 0;
  bool running = true;
  if (!isFinite(start) || start.x.vx < 0.0) {
    running = run.end(result, SimStatus::SolverFailed,
                      "the initial state is not finite or rolls backwards");
  } else {
    // Start-up: the controller may build its first plan for the car as it stands.
    controller.prepare(run.estimate());
  }
  while (running) {
    if (run.time() >= options.max_time_s - 1e-9) {
      running = run.end(result, SimStatus::TimeLimit,
                        "simulated time limit of " + std::to_string(options.max_time_s) +
                            " s reached after " + std::to_string(run.lapsCompleted()) + " laps");
      break;
    }
    if (options.time_budget_s > 0.0 && seconds(Clock::now() - wall_start) > options.time_budget_s) {
      running = run.end(result, SimStatus::TimeLimit,
                        "wall-clock budget of " + std::to_string(options.time_budget_s) +
                            " s exhausted at t = " + std::to_string(run.time()) + " s");
      break;
    }
    const CarState truth = run.truth();
    const CarState measured = noise.apply(run.estimate());
    const Clock::time_point solve_start = Clock::now();
    const ControlOutput out = controller.control(measured);
    const double solve_s = seconds(Clock::now() - solve_start);
    // A non-finite command would poison the plant: count it as a failed step and hold the
    // actuators where they are heading.
    const std::optional<ActuatorCommand> command = actuatorCommand(plant, options, out);
    if (!command && options.actuator == ActuatorInput::Targets && !out.has_targets) {
      running = run.end(result, SimStatus::SolverFailed,
                        "the controller gives no actuator targets (ControlOutput::has_targets) "
                        "for the `targets` actuator");
      break;
    }
    const ActuatorCommand applied = command ? *command : holdingCommand(run.estimate());
    consecutive_failures = out.ok && command ? 0 : consecutive_failures + 1;
    result.log.push_back(
        logRow(track, run.state(), truth, run.time(), applied.rates, out, solve_s));
    if (consecutive_failures > options.max_consecutive_failures) {
      running = run.end(result, SimStatus::SolverFailed,
                        "the controller failed " + std::to_string(consecutive_failures) +
                            " consecutive steps (at t = " + std::to_string(run.time()) + " s)");
      break;
    }
    running = run.advance(applied, result);
    if (running && progress && run.progressDue()) {
      const SimProgress report{run.time(), run.lapsCompleted(), wrapPeriodic(run.state().s, track.length()),
                               result.lap_times_s.empty() ? 0.0 : result.lap_times_s.back()};
      if (!progress(report)) {
        running = run.end(result, SimStatus::Cancelled,
                          "cancelled at t = " + std::to_string(run.time()) + " s");
      }
    }
  }
  result.steps = static_cast<int>(result.log.size());
  result.sim_time_s = run.time();
  result.wall_time_s = seconds(Clock::now() - wall_start);
  return result;
}

CarState flyingStart(const RaceLine& line, const VehicleParams& vehicle, ModelKind longitudinal) {
  if (line.size() == 0) throw std::invalid_argument("flyingStart: empty race line");
  const double ax = line.ax.empty() ? 0.0 : line.ax[0];
  if (!std::isfinite(ax)) throw std::invalid_argument("flyingStart: the line's a_x is not finite");
  CarState car;
  car.x = line.x[0];
  car.y = line.y[0];
  car.psi = line.psi[0];
  car.vx = line.vx[0];
  car.r = line.vx[0] * line.kappa[0];
  car.delta = std::clamp(std::atan(vehicle.wheelbase() * line.kappa[0]), -vehicle.steering_max,
                         vehicle.steering_max);
  // The command of the line's own acceleration there, not a steady speed's: track_5's cone map
  // starts in a braking zone (-9.3 m/s^2), and a car put there at cruise throttle arrived at its
  // first corner 1.6 m/s above the plan's braking bound, shed it by weaving, and left the track
  // at 1.7 s. On the bare mass: the command with the wheels' mass too (the exact one for the
  // `full` plant) left track_5's first corner once in 126 FS runs, this one in none (docs/mpc.md
  // "The flying start's command").
  const double drag = dragCoefficientOf(vehicle, longitudinal);
  const double force = vehicle.mass * ax + vehicle.rolling_resistance + drag * car.vx * car.vx;
  car.T = std::clamp(force / vehicle.motor_force, vehicle.throttle_min, vehicle.throttle_max);
  return car;
}

ModelKind longitudinalModelOf(const SimOptions& options) {
  return options.plant == PlantKind::Full ? ModelKind::Car : options.model;
}

}  // namespace pitwall
