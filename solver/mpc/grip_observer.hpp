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
// axle distance. Sums forget with a time constant; estimate() is their ratio, once they hold
// enough cornering.
// Fixed-size, no allocation after construction: it runs inside the control step.

#include <array>

#include "solver/sim/car_state.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

struct GripObserverSettings {
  double time_constant_s = 4.0;  // the sums' forgetting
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
  // and at least this many samples (one second of them): a hard corner right after a flying
  // start gave 1000 in 7-19 samples, whose estimate (0.95-0.97 on the full plant at the file's
  // grip: the plant still settling from the start's state) took 9 of 46 FS runs off 1.
  int min_samples = 40;
  // The belief moves off 1 once the estimate falls below act_below, and back to 1 once it rises
  // above release_above: a car at its file's grip (whose estimate scatters around 1 by what the
  // model leaves out) keeps the planned grip, a car with clearly less plans with it.
  double act_below = 0.97;
  double release_above = 0.985;
  double min_belief = 0.6;          // the belief never goes lower (a wrong sample is bounded)
  double spacing_tolerance = 0.05;  // of the period: states further apart break the window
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

  // S_phi,y / S_phi,phi, or 1 while the sums hold less than min_information or fewer than
  // min_samples samples have been taken.
  double estimate() const;
  double information() const { return s_pp_; }
  int samples() const { return samples_; }
  // The grip scale to plan with, relative to the model's: 1, or the estimate (within
  // [min_belief, 1]) while it is below the hysteresis band.
  double belief() const { return belief_; }

 private:
  // The model at one state: its accelerations a(1) and their derivatives phi in g.
  struct ModelPoint {
    double time = 0.0, vx = 0.0, vy = 0.0, r = 0.0, T = 0.0;
    double a_vy = 0.0, a_r = 0.0, phi_vy = 0.0, phi_r = 0.0;
    bool usable = false;  // fast enough, finite
  };
  ModelPoint modelPoint(const CarState& state) const;
  void addSample();

  VehicleParams model_;
  VehicleParams model_up_, model_down_;  // g = 1 +- a step: phi by central differences
  double dt_;
  GripObserverSettings settings_;
  double forget_;      // exp(-dt / time_constant)
  double yaw_weight_;  // I_z / (m l): dr in the units of dv_y
  std::array<ModelPoint, 5> window_{};
  int count_ = 0;  // states in the window (<= 5), the newest at window_[4]
  double s_pp_ = 0.0, s_py_ = 0.0;
  int samples_ = 0;
  double belief_ = 1.0;
};

}  // namespace pitwall
