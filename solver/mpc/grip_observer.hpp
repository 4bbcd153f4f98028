#pragma once

// The grip the car shows, learnt while it drives: a recursive least-squares estimate of one
// scale g on both tyres' D from the measured lateral and yaw accelerations (docs/mpc.md "The
// grip observer"). A car whose grip is below its vehicle file's (a cold or wet track) takes the
// line's corners too fast until the controller plans with less; the offline pipeline
// (solver/identify, `sim --adapt`) learns it from a whole lap, this from the last few seconds.
//
// Each state adds one sample, over the last five states (four periods): the change of v_y and
// of r across them against the model's accelerations integrated over them (Simpson's rule on
// the model at each state and the actuators' reported positions). In this integral form nothing
// is differentiated: the states' noise enters once, not over dt, and a steering angle that
// moves within the window is seen by both sides alike (the derivative at the middle state
// against the model there scattered by +-40% per sample where the steering zigzagged). The
// model's accelerations are a0 + g phi in g (the tyres' lateral forces are proportional to D;
// the car model's loads move with it only through the front tyre's share of the drag, so phi is
// the derivative at g = 1). Channels are weighted as forces: m dv_y and I_z dr / l, l the mean
// axle distance. The sums forget with a time constant in time (every state, sample or not);
// estimate() is their ratio once they hold enough cornering.
// Fixed-size, no allocation after construction: it runs inside the control step.

#include <array>

#include "solver/sim/car_state.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

struct GripObserverSettings {
  double time_constant_s = 4.0;  // the sums' forgetting, in time
  double min_speed_mps = 5.0;    // below it the slip angles say little of the tyres
  // Samples whose driver command exceeds this in size anywhere in the window are left out: a
  // steered wheel's drive or brake force turns with it (F_x sin(delta) into or out of the turn),
  // which the models leave out, and near the apex, with little of either, the tyres' lateral
  // grip is seen alone (the outside plant at its file's grip: 1.011-1.017 with 0.15, 1.024-1.040
  // with 0.3, 1.03-1.047 with every sample).
  double max_throttle = 0.15;
  // Enough cornering to tell the grip: the weighted sum of phi^2 [(m/s^2)^2 samples], about
  // one second of cornering at 5 m/s^2 of lateral tyre force.
  double min_information = 1000.0;
  // and at least this many samples since the sums last held less: the first windows of a hard
  // corner read low (a turn-in, before the car settles into the corner). On the full plant at the
  // file's grip the first 10-30 samples after a flying start read 0.95-0.97 and, counted, moved 9
  // of the 46 FS runs of seed 1 with 0 and 10 samples, one with 25; with 40 none of 92 (seeds 1 and
  // 2). It costs learning from rest (the outside plant at 0.9 of the grip, FSG, rates: learnt
  // at 7.6 s against 3.2 s with none).
  int min_samples = 40;
  // The belief moves off 1 once the estimate falls below act_below, and back to 1 once it rises
  // above release_above: a car at its file's grip (whose estimate scatters around 1 by what the
  // model leaves out) keeps the planned grip, a car with clearly less plans with it.
  double act_below = 0.97;
  double release_above = 0.985;
  // Once it acts, the belief is this much below the estimate: what the estimate cannot see of a
  // car that is not its model (the outside plant at its file's grip reads 1.008-1.017, and
  // 0.909-0.917 at 0.9 of it, where planning with 0.92 still spun once in 16 runs).
  double margin = 0.02;
  double min_belief = 0.6;  // the belief never goes lower
  // A sample whose lateral acceleration (and yaw, as force) the model at g = 1 misses by more
  // than this is a glitch of the estimator, not a tyre (10 m/s^2: a whole g).
  double max_residual_mps2 = 10.0;
  // Of the period: states further apart or closer break the window (an estimator's jitter of a
  // few milliseconds keeps it; Simpson's rule takes the states as evenly spaced).
  double spacing_tolerance = 0.2;
};

class GripObserver {
 public:
  // `model` is the controller's planning vehicle without the actuators' lags (the reported
  // delta and T are the actuators' positions), at the grip it believes to begin with: the
  // estimate is relative to it. `dt` is the control period.
  GripObserver(const VehicleParams& model, double dt, const GripObserverSettings& settings = {});

  // The state the controller is answering (a measured one: time, velocities, actuators).
  void add(const CarState& state);
  // Forgets the window of states (a gap in the stream), keeps what was learnt.
  void restartWindow() { count_ = 0; }

  // Whether the sums tell the grip: at least min_information of phi^2 in them and min_samples
  // samples taken since they last held less.
  bool determined() const;
  // S_phi,y / S_phi,phi, relative to the model's grip; 1 while not determined().
  double estimate() const;
  double information() const { return s_pp_; }
  int samples() const { return samples_; }
  // The grip scale to plan with, relative to the model's: 1, or the estimate (within
  // [min_belief, 1]) while it is below the hysteresis band. It moves only while determined():
  // without evidence it stays what the last evidence made it.
  double belief() const { return belief_; }

 private:
  // The model at one state: its accelerations a(1) and their derivatives phi in g.
  struct ModelPoint {
    double time = 0.0, vx = 0.0, vy = 0.0, r = 0.0;
    double a_vy = 0.0, a_r = 0.0, phi_vy = 0.0, phi_r = 0.0;
    bool usable = false;  // fast enough, off the throttle, finite
  };
  ModelPoint modelPoint(const CarState& state) const;
  void addSample();

  VehicleParams model_;
  VehicleParams model_up_, model_down_;  // g = 1 +- a step: phi by central differences
  double dt_;
  GripObserverSettings settings_;
  double yaw_weight_;  // I_z / (m l): dr in the units of dv_y
  std::array<ModelPoint, 5> window_{};
  int count_ = 0;  // states in the window (<= 5), the newest at window_[4]
  double s_pp_ = 0.0, s_py_ = 0.0;
  int samples_ = 0;         // all samples taken
  int recent_samples_ = 0;  // since the sums last fell below min_information
  bool has_last_time_ = false;
  double last_time_ = 0.0;  // of the last state: the sums forget from it
  double belief_ = 1.0;
};

}  // namespace pitwall
