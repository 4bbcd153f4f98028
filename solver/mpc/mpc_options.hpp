#pragma once

#include <optional>

#include "solver/mpc/qp_kernel.hpp"
#include "solver/qp/ocp_qp_settings.hpp"
#include "solver/sim/actuator_input.hpp"
#include "solver/vehicle/model_kind.hpp"

namespace pitwall {

// delay_steps for the `full` plant's default car, the default of `pitwall sim` and sim jobs there.
inline constexpr int kFullPlantDelaySteps = 2;
// model_wheel_inertia on the `full` plant (its wheels have inertia; the model plant's do not).
inline constexpr bool kFullPlantModelWheelInertia = true;
// steering_rate_weight_scale on the `full` plant. The default car's 1e-3 let the plan steer at
// the 3 rad/s rate limit back and forth; through the plant's unmodelled 30 ms steering lag and
// its estimation noise that became a 4-5 Hz yaw limit cycle at 28-30 m/s (steering angle s.d.
// 0.06 rad on berlin's straights) that walked the car off modena, berlin and the Liniger track.
// 10x (1e-2) lapped all five previously-off tracks with noise seeds 1 and 2; 3x left modena and
// berlin, 100x left berlin. Other seeds still left the long tracks now and then, until the
// steering lag was modelled too (model_steering_lag, docs/mpc.md).
inline constexpr double kFullPlantSteeringRateWeightScale = 10.0;

// model_steering_lag on the `full` plant (its steering follows the command with a lag).
inline constexpr bool kFullPlantModelSteeringLag = true;

// What the new last stage of the shifted plan takes each step. Repeated: its predecessor's
// input, which hands a braking tail on from step to step; one proximal QP a step did not lift it
// (Sochi's long left-hander with the targets wiring braked along the whole plan for 6 s with no
// row active). Driver: the input of a driver heading for the terminal speed bound (the cold
// start's rollout), but its steering made a QP of the car binary's fault replay fail.
// DriverThrottle (the default): the driver's throttle and the repeated steering; with it the
// targets wiring laps within 0.5% of the rates one (docs/mpc.md "The driver's throttle in the
// tail").
enum class MpcTail { Repeated, DriverThrottle, Driver };

struct MpcOptions {
  // The equations the controller predicts with (docs/vehicle.md "Models"): Car, the vehicle
  // file's whole car, or Paper, the paper's model. With Car and model_steering_lag (below) the
  // prediction also carries the steering's and the motor's lags (the plant section's time
  // constants), as their response to the planned ramp.
  ModelKind model = ModelKind::Paper;
  // With the car model: how the prediction shares each tyre's friction (CarFriction,
  // vehicle_params.hpp). The LTO plans per wheel, the car the plant is. The controller plans
  // per axle: per wheel, the nearly unloaded inner wheel's row forbade braking in a corner the
  // car entered off its plan, and the combined slip's coupling swung the one-QP-a-step
  // linearisation. On the full plant with each track's car-model LTO line, one flying lap, seed
  // 1, both wirings: per wheel 23 of the 46 runs on the FS tracks left the corridor; per axle
  // none of the 96 on all 48 tracks (docs/mpc.md "Per axle in the prediction").
  CarFriction car_friction = CarFriction::PerAxle;
  int horizon = 40;                       // T steps (paper: 40 = 1 s)
  double dt = 0.025;                      // control period and discretisation step [s]
  bool terminal_speed_constraint = true;  // v_x,T <= V̄_x(s_T) from the LTO profile
  // The terminal bound is (1 - terminal_speed_margin) V̄_x(s_T).
  double terminal_speed_margin = 0.0;
  // And the plan ends at no less than terminal_speed_floor V̄_x(s_T) (soft, like the bound): a
  // plan that may brake to a crawl at its end lets the terminal cost on n and mu buy alignment
  // with speed, and once the low-speed branch made slow tails well modelled, the real-time
  // iterations let them grow step by step (the shifted tail repeats its braking input): plan
  // ends fell to v_x,min in the hairpins of thin.yaml and modena, laps +13-16% on the full plant.
  // Full plant, seed 1, one flying lap: thin 13.44 s with 0.5, 13.30 s with 0.6 and 0.7 (13.34 s
  // before the branch), modena 80.16 / 79.98 / 79.68 s, FSG unchanged; with 0.7 Catalunya spun
  // on its main straight (the floor against the friction rows of a top-speed yaw weave, slacks
  // 10-20), with 0.6 it laps in 161.5 s.
  double terminal_speed_floor = 0.6;
  // In a braking zone every stage's speed is bounded by braking_speed_factor V̄_x(s_k), not only
  // the plan's end (soft, like the terminal bound). A braking zone is where the profile falls
  // at more than braking_deceleration_mps2 over the next braking_lookahead_m,
  // (V̄_x(s)^2 - V̄_x(s + L)^2) / 2L. The terminal bound alone lets a plan brake late and soft,
  // just enough to meet it one horizon ahead (every metre per second kept is progress); on the
  // full plant the car then arrived fast at the corner, the inner wheel's row capped its
  // braking, and it slid wide. With the car model, the 23 FS tracks, both wirings and noise
  // seeds 1-8 (368 runs; gap to the car LTO median / p90 / worst):
  //   without:                         362 lapped, +2.4% / +4.8% / +13.1%
  //   0.98, 5 m, any fall (0 m/s^2):   368,        +1.6% / +3.7% / +9.8%
  //   0.98, 5 m, 0.5 m/s^2 (default):  367,        +1.3% / +3.8% / +9.0%
  //   1.0 / 0.96 (any fall):           368 / 368,  +1.9% / +2.7% median
  //   lookahead 1 m / 10 m:            364 / 365
  //   the bound at every stage, braking or not: +3.0% median.
  // On the F1 circuits (seed 1, 50 runs) any fall cost 1.3 points of median (+0.5% to +1.8%:
  // the profile dips gently for long stretches there); from 0.5 m/s^2 on, +0.5%. (docs/mpc.md
  // "Braking zones".) With the paper's model the bound cost 0.5 points of FS median (+2.3% to
  // +2.8% on its own LTO), so nullopt means: 0.98 with the car model, off with the paper's
  // (brakingSpeedFactor); 0 is off.
  std::optional<double> braking_speed_factor;
  double braking_lookahead_m = 5.0;
  double braking_deceleration_mps2 = 0.5;
  // A car that arrives faster than the profile cannot meet the bound: each stage's bound is
  // then the speed that braking from the measured v_x at braking_reach_share of the car's
  // friction-limited deceleration reaches (ellipse_scale min|D| g, without downforce: 10.05
  // m/s^2 for the default car), whichever is higher. Without it the plan paid the slack it
  // could not brake off by turning the car across its path (body v_x falls as the car
  // yaws): on FSG, seed 4, targets, it spun in the first hairpin of lap 8 after a 6 m/s slack.
  // FS tracks x both wirings x seeds 1-8 (368 runs; laps, median / p90 / worst):
  //   without:        367, +1.3% / +3.8% / +9.0%
  //   10 m/s^2:       368, +1.25% / +3.3% / +13.0% (track_2's cones, a run that sits at a
  //                   tyre's peak for 200 m)
  //   8 / 12 m/s^2:   367 / 364
  // 15 flying laps of FSG x seeds 1-16 x both wirings: 0 exits in 480 laps, 2 in 463 without;
  // the outside plant at grip 1.0: 16 of 16 within 0.1 m, as without (docs/mpc.md "Body speed,
  // the reach and the tyre's peak"). 0 is the bound the profile alone sets.
  double braking_reach_share = 0.8;
  // The grip the car is believed to have relative to its vehicle file (e.g. 0.9 on a wet or cold
  // track): the controller plans with D g on both axles and bounds the terminal speed by
  // sqrt(g) V̄_x (at a given curvature the cornering speed scales with the square root of the
  // grip), so a race line computed for the nominal car can be raced by a weaker one (docs/mpc.md).
  double grip_scale = 1.0;
  // With the terminal bound, also a terminal cost q_n,T n_T^2 + q_mu,T mu_T^2: the LTO's speed
  // profile is a safe continuation of the plan only from a state near the line. Without it
  // (T = 40 on FSG) plans met the speed bound at the apex heading 17 degrees off the line, and the
  // car ran wide at the exit (docs/mpc.md).
  double terminal_lateral_weight = 100.0;
  double terminal_heading_weight = 100.0;
  // The MPC plans this far inside the track edges [m] (back-off): linearised soft rows, the
  // model mismatch of the fixed kappa per stage and the plant's finer integration let the car
  // drift a few centimetres past what the plan allowed. nullopt: the vehicle file's
  // edge_margin_m, the corridor the LTO plans its race line in (one corridor for both levels;
  // a margin of its own leaves the line outside the controller's corridor at the apexes).
  std::optional<double> track_margin_m;
  // The car's dead time plus estimation latency in control periods
  // (solver/mpc/inputs_in_flight.hpp): the plan starts from the measured state rolled forward
  // through the commands in flight. 0 = the paper (no delay). The `full` plant's defaults (25 ms
  // dead time, 30 ms steering lag, 10 ms latency) want 2 (docs/mpc.md).
  int delay_steps = 0;
  // Plan with the wheels' rotational inertia on v_x (rotating_mass = the vehicle file's
  // plant.wheel_* as an equivalent mass, 30 kg on the default car, 16% of its mass). Off = the
  // paper's model. Without it the `full` plant braked 14% less than planned, arrived at the
  // corners above the plan's speed, slid in them (v_y up to 1-3 m/s) and 5 of 26 tracks left
  // the track; no track margin from 0.10 to 0.20 m fixed that (docs/mpc.md).
  bool model_wheel_inertia = false;
  // Multiplies the vehicle file's mpc_weights.steering_rate (1 = the file's, the paper's).
  double steering_rate_weight_scale = 1.0;
  // Model the steering's first-order lag behind its command (the vehicle file's
  // plant.steering_time_constant) in the delay compensation: the measured state is rolled
  // forward with the angle the wheels will have, and the plan starts from the commanded angle.
  // Off = the paper's model (the measured angle is the plan's). Without it the full plant's
  // 30 ms lag plus the estimation noise became a 3-5 Hz yaw limit cycle at 28-30 m/s with the
  // steering at its rate limit: with noise seeds 1-6 berlin left with 4, modena, the Liniger
  // track and 21_05_2023 cones with one each; with it all 36 runs lap (docs/mpc.md).
  bool model_steering_lag = false;
  // How the car takes the command (solver/sim/actuator_input.hpp): with the steering lag
  // modelled, the rates integrate to a ramp of the set point over each step in flight; targets
  // are a set point held from the start of the step.
  ActuatorInput actuator = ActuatorInput::Rates;
  int sqp_iterations = 1;  // real-time iteration: one QP per control step
  // The new last stage of the shifted plan each step (MpcTail, docs/mpc.md "The shifted plan's
  // last stage").
  MpcTail tail = MpcTail::DriverThrottle;
  int cold_start_iterations = 8;  // SQP iterations on the first call / after reset()
  // After a failed QP: true = re-linearise on the shifted previous plan (QP started cold) for
  // recovery_sqp_iterations; false = a fresh rollout with cold_start_iterations, whose work the
  // per-step cap below bounds. The shifted plan failed: on the full plant 4 of 16 FS tracks ended
  // solver_failed with it, and T = 80 on FSG too (its tail has spun out, which is why the QP
  // failed; docs/mpc.md). After max_fallback_steps failures in a row the plan restarts anyway.
  bool recover_from_shifted_plan = false;
  int recovery_sqp_iterations = 1;
  // Cap on the QP iterations of one control step summed over its SQP iterations (0 = none):
  // each QP gets what is left, so no step does more than this much interior-point work. Only
  // prepare() (start-up, before the first state) is not capped.
  // 24, with the multipliers warm-started: FSG's 10 full-plant laps wanted more than 24 at 2
  // of 7360 steps (40 at most), and with the cap all 48 closed tracks lap on the full plant, the
  // six hardest with noise seeds 1-6 too (docs/mpc.md). At about 55 us per QP iteration it keeps
  // the worst step near 1.4 ms. Without warm duals a cap of 20 ended solver_failed on FSG.
  int qp_iterations_per_step = 24;
  // The cap of a step that starts the plan cold (the first state without a prepared plan, and a
  // restart after a failed QP: its QP starts from a rollout or the shifted plan), if larger than
  // the one above. 48 at about 35 us per QP iteration keeps such a step under 2 ms.
  int recovery_qp_iterations_per_step = 48;
  // Proximal weights on the change from the linearisation point: keep each real-time iteration
  // inside the region where the linearisation holds.
  // 1e-2 let the T = 80 plans on the centre line oscillate into QP failures (docs/mpc.md).
  double state_proximal_weight = 1e-1;
  double input_proximal_weight = 1e-3;
  // Soft constraints: L1 (exact) and L2 penalties per unit of violation.
  double track_slack_l1 = 1e3;  // per m
  double track_slack_l2 = 1e4;  // per m^2
  // Friction rows (ellipse norm, lateral force, throttle box; all normalised to the grip).
  double friction_slack_l1 = 1e3;
  double friction_slack_l2 = 1e4;
  double speed_slack_l1 = 10.0;  // terminal speed bound and v_x >= v_x,min, per m/s
  double speed_slack_l2 = 10.0;
  // Projection of the measured position onto the reference path searches this far around the
  // predicted progress [m].
  double projection_window_m = 10.0;
  // After this many consecutive failed QPs the controller reports ok = false every step.
  int max_fallback_steps = 10;
  // How far the first state may be from a plan prepare() built for it to be taken, moved to the
  // state, as a warm step (beyond: a cold start). On FSG with the car settings the moved plans'
  // first QPs took 7-29 iterations within these, against 37-48 for a cold start, and the car
  // drove on as from a cold start (tests/bench/bench_first_reply.cpp, docs/mpc.md "The first
  // reply").
  double prepared_progress_m = 5.0;   // along the reference path
  double prepared_lateral_m = 1.0;    // n
  double prepared_heading_rad = 0.2;  // mu
  double prepared_speed_mps = 3.0;    // v_x
  // The QP's own cap of 50 iterations cut plans off before convergence in the FSG closed loop;
  // 200 took the car from 45 m to 138 m before it left the track (docs/mpc.md).
  // Complementarity is the last test a warm-started QP meets, but loosening it costs laps: at
  // 1e-6 FSG's two full-plant laps took 14% fewer QP iterations, and on the model plant the laps
  // were 19.82 / 19.55 / 19.94 s against 19.51 / 19.50 / 19.50 s at 1e-8 (docs/mpc.md).
  // Each real-time QP also starts from the shifted multipliers of the one before
  // (warm_start_duals): on FSG's 10 full-plant laps that took the median QP from 13 to 10
  // iterations and the total by 20%, with the same lap times (docs/mpc.md).
  // Which compiled copy of the QP solver runs it: Auto = AVX2 + FMA where the CPU has them
  // (20% faster per QP on FSG, docs/mpc.md), unless the environment's PITWALL_QP_KERNEL says
  // otherwise. Both give the same solutions up to rounding.
  QpKernel qp_kernel = QpKernel::Auto;
  OcpQpSettings qp = [] {
    OcpQpSettings s;
    s.max_iterations = 200;
    s.warm_start_duals = true;
    return s;
  }();
  // The QP's split primal and dual step lengths (OcpQpSettings::split_step). qpSettingsOf sets
  // qp.split_step from this, so a qp.split_step set directly is overwritten. nullopt: on with
  // the car model, off with the paper's. FSG, car at
  // both levels, full plant, 10 flying laps: 11% fewer QP iterations (median 12 -> 10 per
  // step), solve median 0.54 -> 0.48 ms. On the 23 FS tracks x both wirings x seeds 1-8, with
  // the bound on cut QPs that split steps need (MpcCurv::solveOnce): 367 of 368 runs lap (366
  // without), gap median / p90 +1.3 / +3.1% (+1.3 / +3.3%), runs over +6% 3 (8). The paper's
  // model gains as many iterations and laps the same 368 runs as without, but its closed loop
  // is the paper's reproduction: it stays bit-identical (docs/mpc.md "Split step lengths in
  // the car's QP").
  std::optional<bool> qp_split_step;
  // Learn the grip while driving (GripObserver, grip_observer.hpp): once the measured lateral
  // and yaw accelerations show clearly less grip than grip_scale's, plan with what they show
  // (both tyres' D, the terminal bound's square root, the braking reach). nullopt: on with the
  // car model, whose line spends the grip the paper's leaves as a margin, off with the paper's
  // (its closed loop reproduces the paper's and stays as it was).
  std::optional<bool> grip_observer;
};

// Whether the controller learns the grip (MpcOptions::grip_observer resolved for the model).
inline bool gripObserverOf(const MpcOptions& o) {
  return o.grip_observer.value_or(o.model == ModelKind::Car);
}

// The QP settings in effect: MpcOptions::qp with qp_split_step resolved for the model.
inline OcpQpSettings qpSettingsOf(const MpcOptions& o) {
  OcpQpSettings s = o.qp;
  s.split_step = o.qp_split_step.value_or(o.model == ModelKind::Car);
  return s;
}

// The braking zones' speed factor in effect (MpcOptions::braking_speed_factor): 0 when off.
inline double brakingSpeedFactor(const MpcOptions& o) {
  if (o.braking_speed_factor) return *o.braking_speed_factor;
  return o.model == ModelKind::Car ? 0.98 : 0.0;
}

// The settings for a car that is not the controller's model: the `full` plant's defaults above,
// with which its closed loop was validated (docs/mpc.md), and what the car binary starts with.
// The model plant (the paper's set-up) keeps MpcOptions' own defaults.
inline MpcOptions withCarSettings(MpcOptions options) {
  options.delay_steps = kFullPlantDelaySteps;
  options.model_wheel_inertia = kFullPlantModelWheelInertia;
  options.model_steering_lag = kFullPlantModelSteeringLag;
  options.steering_rate_weight_scale = kFullPlantSteeringRateWeightScale;
  return options;
}

}  // namespace pitwall
