#include "solver/mpc/mpc_curv.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "solver/model/constraints.hpp"
#include "solver/model/jet.hpp"
#include "solver/model/powertrain.hpp"
#include "solver/mpc/rk4_step.hpp"
#include "solver/track/periodic_coordinate.hpp"
#include "solver/vehicle/tyre_grip.hpp"

namespace pitwall {
namespace {

constexpr int kTrackRows = kTrackConstraints;
constexpr int kFrictionRows = kFrictionConstraints;
constexpr int kBoxSteer = 0;  // positions in idxbx
constexpr int kBoxThrottle = 1;
constexpr int kBoxSpeed = 2;
constexpr double kNoBound = std::numeric_limits<double>::infinity();
// Keeps sqrt(e) differentiable at zero force; 1e-6 of the grip squared changes nothing else.
constexpr double kEllipseFloor = 1e-6;
// The rise of the lowest speed a plan may have, from a standing start [m/s^2]: a quarter of what
// the default car's motor gives on the grid, reached within a step or two of throttle rate.
constexpr double kStartAcceleration = 2.0;
// A warm QP of a cold start's later SQP iteration takes 8-15 interior-point iterations on FSG:
// with fewer left in the step's budget it would be cut off, so it waits for the next step.
constexpr int kCompletionMinimumIterations = 12;
// A first state within this fraction of MpcOptions::prepared_* of a prepared state takes its
// plan unmoved (0.5 m along, 0.1 m across, 0.02 rad, 0.3 m/s with the defaults): the offset is
// the estimate's noise, and moving the plan by it (with the SQP iterations that follow a moved
// plan) changed the simulator's full-plant runs, e.g. FSG with the car model at both levels
// passed the left edge by 0.1007 m where it had kept inside 0.1 m.
constexpr double kPreparedAsIs = 0.1;

double frictionCapFront(const VehicleParams& p) {
  return p.ellipse_scale * std::abs(p.tire_front.D) * p.normalLoadFront();
}
double frictionCapRear(const VehicleParams& p) {
  return p.ellipse_scale * std::abs(p.tire_rear.D) * p.normalLoadRear();
}

// |T| at which the motor's share of one axle's ellipse alone uses all of its grip.
double frictionThrottleLimit(const VehicleParams& p) {
  const double share = 0.5 * p.ellipse_long_weight * p.motor_force;
  if (share <= 0.0) return kNoBound;
  return std::min(frictionCapFront(p), frictionCapRear(p)) / share;
}

VehicleParams withGripScale(VehicleParams v, double grip_scale) {
  if (!(grip_scale > 0.0 && grip_scale <= 1.5)) {
    throw std::invalid_argument("MpcOptions::grip_scale must be in (0, 1.5]");
  }
  return withTyreGripScaled(std::move(v), grip_scale);
}

VehicleParams withWheelInertia(VehicleParams v, bool on) {
  v.rotating_mass = on ? v.plant.equivalentWheelMass() : 0.0;
  return v;
}

// The lag of the car model's wheels behind the plan's ramp, delta_wheel = delta - lag
// d(delta)/dt (car_model.hpp). A first-order lag tau behind a settled ramp lags it by tau, and a
// target held from the step's start leads the step's ramp by dt/2 (tau - dt/2). But the term
// also moves the wheels at once when the plan changes its rate, where the real lag takes about
// tau to follow, so the settled value overstates what a new rate does in its first steps. With
// tau in the rates wiring the car-model controller wove at 8-10 m/s (track_2's centre line
// +28%, 21_05_2023's cones +33%) and left track_5; with tau - dt/2 in both wirings, for the
// steering and the motor, all 48 tracks lapped in both (docs/mpc.md "Per axle in the
// prediction").
double predictionLag(double tau, double dt) {
  return std::max(std::max(tau, 0.0) - 0.5 * dt, 0.0);
}

VehicleParams planningVehicle(const VehicleParams& vehicle, const MpcOptions& o) {
  VehicleParams v = withModel(
      withWheelInertia(withGripScale(vehicle, o.grip_scale), o.model_wheel_inertia), o.model);
  if (o.model == ModelKind::Car) v.car_friction = o.car_friction;
  if (o.model == ModelKind::Car && o.model_steering_lag) {
    v.model_steering_lag = predictionLag(v.plant.steering_time_constant, o.dt);
    v.model_motor_lag = predictionLag(v.plant.motor_time_constant, o.dt);
  }
  return v;
}

// The model the grip observer takes the measured accelerations with: the planning vehicle
// without the lags (the state reports the actuators' positions) and, with the car model, each
// wheel's combined slip, which the plan leaves to its friction rows: a car braking or driving
// in a corner has less lateral force than the pure-slip curve, and the estimate would take that
// for less grip (FSG's full plant at the file's grip, over a lap: 0.94 per axle, 1.00 per wheel).
VehicleParams observedVehicle(VehicleParams v) {
  if (v.model == ModelKind::Car) v.car_friction = CarFriction::PerWheel;
  return v;
}

VehicleParams withoutLags(VehicleParams v) {
  v.model_steering_lag = 0.0;
  v.model_motor_lag = 0.0;
  return v;
}

// How far behind the centre the track rows put the rear corners: the body's L_c/2 at speed, the
// rear axle (l_R) in the rolling car of the low-speed branch, blended with its dynamic weight.
// A car rolling without slip moves its rear axle along its heading, so turning from rest towards
// the line never takes the axle's corners out; only the overhang behind it swings out, by at
// most o^2 tan(delta_max) / (2 L) while the car travels o (o = L_c/2 - l_R: 0.685 m and 0.074 m
// at full lock on the default car, inside its 0.10 m edge margin). With the body's corners a car
// at rest on the corridor's edge saw any yaw towards the line as a swing over the edge and
// waited (docs/mpc.md, "Standing at the corridor's edge").
template <typename S>
S rearHalfLength(const VehicleParams& p, const LowSpeedBranch& branch, const S& vx) {
  const double body = 0.5 * p.car_length;
  const double axle = std::min(p.lr, body);
  return axle + (body - axle) * low_speed::dynamicWeight(branch, vx);
}

// The deceleration a braking zone's bound may ask for (MpcOptions::braking_reach_share): a
// share of the friction-limited one of the car without downforce, the weaker axle's grip on
// the whole weight (the believed grip: vehicle is the planning vehicle).
double brakingReach(const VehicleParams& vehicle, const MpcOptions& options) {
  const double grip = std::min(std::abs(vehicle.tire_front.D), std::abs(vehicle.tire_rear.D));
  return options.braking_reach_share * vehicle.ellipse_scale * grip * vehicle.gravity;
}

// The largest stationarity (the QP's Lagrangian gradient, inf-norm) of a QP cut at its cap that
// is still taken as a plan when the QP takes split step lengths (solveOnce).
constexpr double kCutQpStationarityWithSplitSteps = 1e-2;

// The options with qp holding the settings in effect (qpSettingsOf), so that every later use
// of options_.qp sees them.
MpcOptions withQpSettingsResolved(MpcOptions options) {
  options.qp = qpSettingsOf(options);
  return options;
}

}  // namespace

MpcCurv::MpcCurv(const VehicleParams& vehicle, const ReferencePath& reference,
                 const MpcOptions& options)
    : vehicle_(planningVehicle(vehicle, options)),
      rollout_vehicle_(withoutLags(vehicle_)),
      grip_front_D_(vehicle_.tire_front.D),
      grip_rear_D_(vehicle_.tire_rear.D),
      grip_observer_(gripObserverOf(options) ? std::make_unique<GripObserver>(
                                                   observedVehicle(rollout_vehicle_), options.dt)
                                             : nullptr),
      speed_scale_(std::sqrt(options.grip_scale)),
      braking_reach_(brakingReach(vehicle_, options)),
      track_margin_(options.track_margin_m.value_or(vehicle.edge_margin)),
      low_speed_(lowSpeedBranchOf(vehicle)),
      reference_(reference),
      options_(withQpSettingsResolved(options)),
      qp_(options.horizon),
      solver_(makeMpcQpEngine(options_.horizon, options_.qp, options_.qp_kernel)),
      x_bar_(static_cast<size_t>(options.horizon + 1)),
      u_bar_(static_cast<size_t>(options.horizon)),
      s_bar_(static_cast<size_t>(options.horizon + 1)),
      qp_progress_(static_cast<size_t>(options.horizon + 1)),
      in_flight_(options.delay_steps) {}

void MpcCurv::believeGrip(double belief) {
  if (belief == believed_grip_) return;
  believed_grip_ = belief;
  vehicle_.tire_front.D = grip_front_D_ * belief;
  vehicle_.tire_rear.D = grip_rear_D_ * belief;
  rollout_vehicle_.tire_front.D = vehicle_.tire_front.D;
  rollout_vehicle_.tire_rear.D = vehicle_.tire_rear.D;
  speed_scale_ = std::sqrt(options_.grip_scale * belief);
  braking_reach_ = brakingReach(vehicle_, options_);
}

void MpcCurv::reset() {
  // The car is the same after a reset: what the observer learnt stays, its window does not.
  if (grip_observer_) grip_observer_->restartWindow();
  prepared_pending_ = false;
  in_flight_.clear();
  has_commanded_ = false;
  restartPlan();
}

void MpcCurv::restartPlan() {
  has_solution_ = false;
  restart_ = false;
  prepared_ = false;
  cold_sqp_left_ = 0;
  failed_steps_ = 0;
  OcpQpSettings qp_settings = options_.qp;
  qp_settings.warm_start = false;
  solver_->setSettings(qp_settings);
}

State MpcCurv::toPathState(const CarState& state, double& s) const {
  const Track& path = reference_.path();
  const Eigen::Vector2d p(state.x, state.y);
  const Track::Frenet f =
      // A prepared plan was made for where the car was expected, not seen: search the whole path.
      has_solution_ && !prepared_ ? path.project(p, s_bar_[1], options_.projection_window_m)
                                  : path.project(p);
  s = f.s;
  return {
      f.n,    wrapAngle(state.psi - path.heading(f.s)), state.vx, state.vy, state.r, state.delta,
      state.T};
}

void MpcCurv::updateProgress(double s0) {
  const Track& path = reference_.path();
  s_bar_[0] = s0;
  for (int k = 0; k < options_.horizon; ++k) {
    const double sdot = progressRate(x_bar_[k], path.curvature(s_bar_[k]));
    s_bar_[k + 1] = s_bar_[k] + options_.dt * std::max(sdot, 0.0);
  }
}

double MpcCurv::speedTarget(double s) const {
  return std::min(vehicle_.vx_max,
                  (1.0 - options_.terminal_speed_margin) * speed_scale_ * reference_.speedLimit(s));
}

Input MpcCurv::driverInput(const State& x, double s) const {
  const VehicleParams& p = vehicle_;
  const double throttle = 0.5 * std::min(frictionThrottleLimit(p), p.throttle_max);
  const double steer_target = std::clamp(std::atan(p.wheelbase() * reference_.path().curvature(s)),
                                         -p.steering_max, p.steering_max);
  const double throttle_target = x.vx < speedTarget(s) ? throttle : -throttle;
  return {
      std::clamp((steer_target - x.delta) / options_.dt, -p.steering_rate_max, p.steering_rate_max),
      std::clamp((throttle_target - x.T) / options_.dt, -p.throttle_rate_max, p.throttle_rate_max)};
}

void MpcCurv::initialiseTrajectory(const State& x0) {
  // A rollout of the driver (driverInput) rather than of zero input: with zero input a car at
  // v_x,min rolls backwards within the horizon (drag and rolling resistance), which puts the
  // first linearisation where the slip angles are meaningless and the cold QP fails.
  const Track& path = reference_.path();
  double s = last_s_;
  x_bar_[0] = x0;
  for (int k = 0; k < options_.horizon; ++k) {
    const State& xk = x_bar_[k];
    u_bar_[k] = driverInput(xk, s);
    const auto step = rk4Step(vehicle_, xk, u_bar_[k], path.curvature(s), options_.dt);
    x_bar_[k + 1] = step.next;
    x_bar_[k + 1].vx = std::max(x_bar_[k + 1].vx, 0.0);
    s += std::max(step.progress, 0.0);
  }
}

void MpcCurv::shiftTrajectory() {
  const int n = options_.horizon;
  for (int k = 0; k < n; ++k) x_bar_[k] = x_bar_[k + 1];
  for (int k = 0; k + 1 < n; ++k) u_bar_[k] = u_bar_[k + 1];
  // The new last stage starts where the old plan ended (s_bar_[n]). Repeating its predecessor's
  // input there hands every step a tail that continues the plan's last braking, and one
  // proximal QP per step need not lift it: on Sochi's long left-hander the plan braked along its
  // whole horizon for 6 s with no row active and the terminal bound free, where a plan
  // converged for the same state accelerated (docs/mpc.md). The driver's input
  // (MpcOptions::tail) heads for the speed the plan's end may have, so a tail the QP no
  // longer holds down comes back up.
  const double s_last = s_bar_[n];
  if (options_.tail != MpcTail::Repeated) {
    const Input driver = driverInput(x_bar_[n - 1], s_last);
    u_bar_[n - 1].throttle_rate = driver.throttle_rate;
    if (options_.tail == MpcTail::Driver) u_bar_[n - 1].steer_rate = driver.steer_rate;
  }
  const auto step = rk4Step(vehicle_, x_bar_[n - 1], u_bar_[n - 1],
                            reference_.path().curvature(s_last), options_.dt);
  x_bar_[n] = step.next;
  solver_->shiftSolution();
}

void MpcCurv::buildQp(const State& x0) {
  using J7 = Jet<kNx>;
  const Track& path = reference_.path();
  qp_.x0 = toVector(x0);
  std::copy(s_bar_.begin(), s_bar_.end(), qp_progress_.begin());
  for (int k = 0; k <= options_.horizon; ++k) {
    const State& xb = x_bar_[k];
    const double s = s_bar_[k];
    const double kappa = path.curvature(s);
    const ModelState<J7> xj{J7::variable(xb.n, State::kN),   J7::variable(xb.mu, State::kMu),
                            J7::variable(xb.vx, State::kVx), J7::variable(xb.vy, State::kVy),
                            J7::variable(xb.r, State::kR),   J7::variable(xb.delta, State::kDelta),
                            J7::variable(xb.T, State::kT)};
    auto& st = qp_.stages[k];
    st.nbx = 0;
    st.ng = 0;
    addStageCost(k, xj, kappa);
    // Constraints on x_k (stage 0 is the measured state: nothing to constrain there).
    if (k > 0) {
      addStateBoxes(k, s);
      addTrackRows(k, xj, s);
      if (vehicle_.model == ModelKind::Car) {
        addCarFrictionRows(k);
      } else {
        addFrictionRows(k, xj);
      }
    }
    if (k < options_.horizon) addDynamics(k, kappa);
  }
}

// Cost terms on the state, expanded around x_bar (Gauss-Newton for beta, linear progress).
void MpcCurv::addStageCost(int k, const ModelState<Jet<kNx>>& xj, double kappa) {
  using J7 = Jet<kNx>;
  const MpcWeights& w = vehicle_.mpc_weights;
  auto& st = qp_.stages[k];
  const StateVector xv = toVector(x_bar_[k]);
  const J7 sdot = progressRate(xj, kappa);
  // Below the low-speed branch's dynamic speed the sideslip of the rolling car (no slip) is the
  // kinematic one: a car on the grid pays nothing for standing.
  const J7 beta = sideslipMismatch(vehicle_, lowSpeedEvaluationState(vehicle_, low_speed_, xj));
  st.Q.setZero();
  st.Q(State::kN, State::kN) = 2.0 * w.lateral_deviation;
  st.Q(State::kMu, State::kMu) = 2.0 * w.heading_deviation;
  st.Q.noalias() += (2.0 * w.slip_angle) * beta.g * beta.g.transpose();
  st.Q.diagonal().array() += 2.0 * options_.state_proximal_weight;
  if (k == options_.horizon && options_.terminal_speed_constraint) {
    st.Q(State::kN, State::kN) += 2.0 * options_.terminal_lateral_weight;
    st.Q(State::kMu, State::kMu) += 2.0 * options_.terminal_heading_weight;
  }
  st.q = -options_.dt * sdot.g + (2.0 * w.slip_angle * (beta.v - beta.g.dot(xv))) * beta.g -
         (2.0 * options_.state_proximal_weight) * xv;
}

double MpcCurv::throttleLimit(int k) const {
  const VehicleParams& p = vehicle_;
  if (p.model != ModelKind::Car) return frictionThrottleLimit(p);
  // The car model: the wheel with the least load at the plan's state takes a quarter of F_M.
  const double share = 0.25 * p.ellipse_long_weight * p.motor_force;
  if (share <= 0.0) return kNoBound;
  const Input u = k < options_.horizon ? u_bar_[k] : Input{};
  const auto f = modelForces(p, lowSpeedEvaluationState(p, low_speed_, x_bar_[k]), u);
  const double front = 0.5 * f.load_front - std::abs(f.transfer_front);
  const double rear = 0.5 * f.load_rear - std::abs(f.transfer_rear);
  const double cap = p.ellipse_scale * std::min(std::abs(p.tire_front.D) * std::max(front, 0.0),
                                                std::abs(p.tire_rear.D) * std::max(rear, 0.0));
  return cap / share;
}

void MpcCurv::addStateBoxes(int k, double s) {
  const VehicleParams& p = vehicle_;
  auto& st = qp_.stages[k];
  const double throttle_limit = throttleLimit(k);
  st.nbx = kNbx;
  st.idxbx = {State::kDelta, State::kT, State::kVx};
  st.lbx[kBoxSteer] = -p.steering_max;
  st.ubx[kBoxSteer] = p.steering_max;
  // A driver command beyond the friction limit only spins or locks the wheels: plan within it.
  // The power limit (powertrain.hpp) bounds the drive force at the plan's speed, C_m T <=
  // eta P / v_x: in the same soft box, so it changes the QP only where it is the tighter bound
  // and needs no row of its own.
  st.lbx[kBoxThrottle] = std::max(p.throttle_min, -throttle_limit);
  st.ubx[kBoxThrottle] = std::min(
      {p.throttle_max, throttle_limit, powerLimitedThrottle(p, p.throttle_max, x_bar_[k].vx)});
  // The low-speed branch models the car down to standstill, but a racing plan must not choose
  // to stand still: at v_x >= 0 the car stopped in the autoX_Vaudoise_Sponso hairpin on the full
  // plant (standing kept the terminal cost on n and mu lower than any way round the lock). So the
  // plan keeps v_x >= v_x,min as before, and from a standing start a floor that rises to it at
  // kStartAcceleration (soft, like the rest of the box).
  // The car's own speed limit holds along the whole plan, as in the LTO whose profile the
  // terminal bound comes from: without it the closed loop outran the LTO on IMS's straights.
  // The plan's end also keeps terminal_speed_floor of the profile (MpcOptions). Both floors
  // rise no faster than a car starting from the plan's speed at kStartAcceleration can follow.
  const bool terminal = k == options_.horizon && options_.terminal_speed_constraint;
  const double profile = speed_scale_ * reference_.speedLimit(s);
  st.ubx[kBoxSpeed] = terminal ? speedTarget(s) : p.vx_max;
  // Where the profile falls ahead (a braking zone), the plan keeps below it at every stage,
  // not just at its end (MpcOptions::braking_speed_factor, braking_deceleration_mps2), but
  // never below the speed that braking at braking_reach_ from the measured one reaches
  // (MpcOptions::braking_reach_share): a bound no braking can meet is paid for in slack, and
  // the cheapest way to shed body-frame v_x is then to turn the car across its path.
  const double braking = brakingSpeedFactor(options_);
  if (!terminal && k > 0 && braking > 0.0) {
    const double ahead = speed_scale_ * reference_.speedLimit(s + options_.braking_lookahead_m);
    const double deceleration =
        (profile * profile - ahead * ahead) / (2.0 * options_.braking_lookahead_m);
    if (deceleration > options_.braking_deceleration_mps2) {
      double bound = braking * profile;
      if (braking_reach_ > 0.0) {
        bound = std::max(bound, x_bar_[0].vx - braking_reach_ * k * options_.dt);
      }
      st.ubx[kBoxSpeed] = std::min(p.vx_max, bound);
    }
  }
  const double floor =
      terminal ? std::max(p.vx_min, options_.terminal_speed_floor * profile) : p.vx_min;
  st.lbx[kBoxSpeed] =
      std::min(floor, std::max(x_bar_[0].vx, 0.0) + k * options_.dt * kStartAcceleration);
  // The throttle box is soft because it is also a friction row: a measured T past the friction
  // limit (noise, or the plant's own start) must not make the QP infeasible. The speed box is
  // soft at every stage for the same reason: a car measured a little above v_x,max (a real car
  // at top speed, or noise) made the hard box infeasible at stage 1, and the QP failed every few
  // steps on the F1 straights of the outside plant (tests/car/outside_plant).
  st.soft_bx = {false, true, true};
  st.z_bx.setZero();
  st.Z_bx.setZero();
  st.z_bx[kBoxThrottle] = options_.friction_slack_l1;
  st.Z_bx[kBoxThrottle] = options_.friction_slack_l2;
  st.z_bx[kBoxSpeed] = options_.speed_slack_l1;
  st.Z_bx[kBoxSpeed] = options_.speed_slack_l2;
}

// The widths are distances to the edges across the track; a car on the race line at heading mu
// to it is at mu + offset to the edges, and a step n along the line's normal moves it n
// cos(offset) across the track.
void MpcCurv::addTrackRows(int k, const ModelState<Jet<kNx>>& xj, double s) {
  using J7 = Jet<kNx>;
  const Track& path = reference_.path();
  auto& st = qp_.stages[k];
  const StateVector xv = toVector(x_bar_[k]);
  const double edge_offset = reference_.edgeHeadingOffset(s);
  ModelState<J7> across = xj;
  across.n = xj.n * std::cos(edge_offset);
  across.mu = xj.mu + edge_offset;
  const auto track = bodyCornerRows(vehicle_, across, 0.5 * vehicle_.car_length,
                                    rearHalfLength(vehicle_, low_speed_, xj.vx));
  const double w_left = path.widthLeft(s) - track_margin_;
  const double w_right = path.widthRight(s) - track_margin_;
  const double widths[kTrackRows] = {w_left, w_left, w_right, w_right};
  st.ng = kTrackRows + 2 * kFrictionRows;
  st.C.setZero();
  st.D.setZero();
  for (int i = 0; i < kTrackRows; ++i) {
    st.C.row(i) = track[i].g.transpose();
    st.lg[i] = -kNoBound;
    st.ug[i] = widths[i] - track[i].v + track[i].g.dot(xv);
    st.soft_g[i] = true;
    st.z_g[i] = options_.track_slack_l1;
    st.Z_g[i] = options_.track_slack_l2;
  }
}

// The ellipse as a norm, sqrt(e) <= 1: its linearisation is the tangent of the ellipse in the
// direction of the current force, exact where the plan uses all the grip. The squared form e <= 1
// linearises to a cut (1 + e_bar) / (2 sqrt(e_bar)) times further out, which lets a real-time
// iteration plan several times the available grip at small forces. The lateral-force rows and
// the throttle box bound the two force components on their own (both exact or nearly linear in
// the state), so a cut pointing the wrong way cannot. Below the low-speed branch's dynamic speed
// the forces are those of the rolling car: at standstill no grip is in use.
void MpcCurv::addFrictionRows(int k, const ModelState<Jet<kNx>>& xj) {
  using J7 = Jet<kNx>;
  const VehicleParams& p = vehicle_;
  auto& st = qp_.stages[k];
  const StateVector xv = toVector(x_bar_[k]);
  const auto forces = modelForces(p, lowSpeedEvaluationState(p, low_speed_, xj));
  const auto ellipse = frictionEllipse(p, forces);
  const J7 lateral[kFrictionRows] = {forces.fy_front / frictionCapFront(p),
                                     forces.fy_rear / frictionCapRear(p)};
  for (int i = 0; i < kFrictionRows; ++i) {
    const J7 norm = sqrt(ellipse[i] + kEllipseFloor);
    const int cut = kTrackRows + i;
    st.C.row(cut) = norm.g.transpose();
    st.lg[cut] = -kNoBound;
    st.ug[cut] = 1.0 - norm.v + norm.g.dot(xv);
    const int side = kTrackRows + kFrictionRows + i;
    st.C.row(side) = lateral[i].g.transpose();
    const double offset = lateral[i].g.dot(xv) - lateral[i].v;
    st.lg[side] = -1.0 + offset;
    st.ug[side] = 1.0 + offset;
    for (int row : {cut, side}) {
      st.soft_g[row] = true;
      st.z_g[row] = options_.friction_slack_l1;
      st.Z_g[row] = options_.friction_slack_l2;
    }
  }
}

MpcCurv::StagePoint MpcCurv::stagePoint(int k) const {
  using J9 = Jet<kNx + kNu>;
  const State& xb = x_bar_[k];
  // The terminal stage has no input: its rows see the lags' inputs as 0.
  const bool has_input = k < options_.horizon;
  const Input ub = has_input ? u_bar_[k] : Input{};
  StagePoint point{{J9::variable(xb.n, State::kN), J9::variable(xb.mu, State::kMu),
                    J9::variable(xb.vx, State::kVx), J9::variable(xb.vy, State::kVy),
                    J9::variable(xb.r, State::kR), J9::variable(xb.delta, State::kDelta),
                    J9::variable(xb.T, State::kT)},
                   {J9(ub.steer_rate), J9(ub.throttle_rate)},
                   {}};
  if (has_input) {
    point.u = {J9::variable(ub.steer_rate, kNx), J9::variable(ub.throttle_rate, kNx + 1)};
  }
  point.z << toVector(xb), toVector(ub);
  return point;
}

void MpcCurv::addCarFrictionRows(int k) {
  using J9 = Jet<kNx + kNu>;
  const VehicleParams& p = vehicle_;
  auto& st = qp_.stages[k];
  const StagePoint point = stagePoint(k);
  const auto forces = modelForces(p, lowSpeedEvaluationState(p, low_speed_, point.x), point.u);
  const auto wheels = frictionRows(p, forces);
  const auto& zv = point.z;
  // The lateral rows bound each axle's force per load, which has no gradient at the tyre's
  // peak. A row on the Magic Formula's angle instead (the same bound below the peak, a
  // gradient past it) was tried with the reach and not kept: better gaps on the project's
  // plant, worse on the outside one (docs/mpc.md "Body speed, the reach and the tyre's peak").
  const J9 lateral[kFrictionRows] = {
      forces.lateral_per_load_front / (p.ellipse_scale * std::abs(p.tire_front.D)),
      forces.lateral_per_load_rear / (p.ellipse_scale * std::abs(p.tire_rear.D))};
  for (int i = 0; i < kFrictionRows; ++i) {
    // Per axle: the axle's row. Per wheel: the wheel of axle i that the lateral transfer
    // unloads, the one whose ellipse binds first.
    const J9& wheel = p.car_friction == CarFriction::PerAxle   ? wheels[i]
                      : wheels[2 * i].v >= wheels[2 * i + 1].v ? wheels[2 * i]
                                                               : wheels[2 * i + 1];
    const J9 norm = sqrt(wheel + kEllipseFloor);
    const int cut = kTrackRows + i;
    const int side = kTrackRows + kFrictionRows + i;
    const J9* rows[2] = {&norm, &lateral[i]};
    const int at[2] = {cut, side};
    for (int j = 0; j < 2; ++j) {
      const J9& row = *rows[j];
      st.C.row(at[j]) = row.g.template head<kNx>().transpose();
      st.D.row(at[j]) = row.g.template tail<kNu>().transpose();
      st.soft_g[at[j]] = true;
      st.z_g[at[j]] = options_.friction_slack_l1;
      st.Z_g[at[j]] = options_.friction_slack_l2;
    }
    st.lg[cut] = -kNoBound;
    st.ug[cut] = 1.0 - norm.v + norm.g.dot(zv);
    const double offset = lateral[i].g.dot(zv) - lateral[i].v;
    st.lg[side] = -1.0 + offset;
    st.ug[side] = 1.0 + offset;
  }
}

// x_{k+1} = A x + B u + b, the RK4 step linearised at (x_bar, u_bar), and the input cost.
void MpcCurv::addDynamics(int k, double kappa) {
  using J9 = Jet<kNx + kNu>;
  const VehicleParams& p = vehicle_;
  const MpcWeights& w = p.mpc_weights;
  auto& st = qp_.stages[k];
  const State& xb = x_bar_[k];
  const Input& ub = u_bar_[k];
  const ModelState<J9> xz{J9::variable(xb.n, State::kN),   J9::variable(xb.mu, State::kMu),
                          J9::variable(xb.vx, State::kVx), J9::variable(xb.vy, State::kVy),
                          J9::variable(xb.r, State::kR),   J9::variable(xb.delta, State::kDelta),
                          J9::variable(xb.T, State::kT)};
  const ModelInput<J9> uz{J9::variable(ub.steer_rate, kNx),
                          J9::variable(ub.throttle_rate, kNx + 1)};
  const auto next = rk4Step(p, xz, uz, kappa, options_.dt).next.toArray();
  const StateVector xv = toVector(xb);
  const InputVector uv = toVector(ub);
  for (int i = 0; i < kNx; ++i) {
    st.A.row(i) = next[i].g.template head<kNx>().transpose();
    st.B.row(i) = next[i].g.template tail<kNu>().transpose();
    st.b[i] = next[i].v;
  }
  st.b.noalias() -= st.A * xv;
  st.b.noalias() -= st.B * uv;

  st.R.setZero();
  st.R(0, 0) = 2.0 * options_.steering_rate_weight_scale * w.steering_rate;
  st.R(1, 1) = 2.0 * w.throttle_rate;
  st.R.diagonal().array() += 2.0 * options_.input_proximal_weight;
  st.r = -(2.0 * options_.input_proximal_weight) * uv;
  st.S.setZero();
  st.lbu = InputVector(-p.steering_rate_max, -p.throttle_rate_max);
  st.ubu = InputVector(p.steering_rate_max, p.throttle_rate_max);
}

bool MpcCurv::solveOnce(const State& x0, int& iterations) {
  buildQp(x0);
  const OcpQpInfo& info = solver_->solve(qp_);
  iterations += info.iterations;
  // A QP cut at its cap is still a plan when its iterate keeps the dynamics and the rows. With
  // split step lengths the primal gets there long before the multipliers do, so such an iterate
  // must also be near stationary: at T = 80 from a flying start on FSG (the paper's controller
  // (2) with the car model) cut QPs with a stationarity of 0.07-0.5 were taken as plans and the
  // car left the track in 5 of 6 noise seeds; with the bound `pitwall sim` laps all 6 on the
  // exported line (docs/mpc.md).
  const bool cut_but_feasible =
      info.status == OcpQpStatus::MaxIterations && info.equality < 1e-6 && info.inequality < 1e-4 &&
      (!options_.qp.split_step || info.stationarity < kCutQpStationarityWithSplitSteps);
  const bool usable = info.status == OcpQpStatus::Solved || cut_but_feasible;
  if (!usable) return false;
  const auto& sol = solver_->solution();
  for (int k = 0; k <= options_.horizon; ++k) {
    x_bar_[k] = State::fromVector(sol.stages[k].x);
    if (k < options_.horizon) u_bar_[k] = inputFromVector(sol.stages[k].u);
  }
  return true;
}

Input MpcCurv::brakingInput(const State& x0) const {
  // No plan to follow: centre the steering and brake, both at their maximum rates.
  const VehicleParams& p = vehicle_;
  const double steer =
      std::clamp(-x0.delta / options_.dt, -p.steering_rate_max, p.steering_rate_max);
  const double brake =
      std::clamp((p.throttle_min - x0.T) / options_.dt, -p.throttle_rate_max, p.throttle_rate_max);
  return {steer, brake};
}

double MpcCurv::steeringLag() const {
  return options_.model_steering_lag ? std::max(vehicle_.plant.steering_time_constant, 0.0) : 0.0;
}

State MpcCurv::planStart(const State& measured, double& s0) const {
  const double lag = steeringLag();
  // The body is rolled through the steps in flight with the throttle the controller commanded
  // (which contains every rate sent) and, with the lag modelled, the angle the wheels will have.
  State start = measured;
  start.T = commanded_.T;
  const VehicleParams& rollout = rollout_vehicle_;
  State x0 = lag > 0.0 ? in_flight_.predict(rollout, reference_.path(), start, s0, options_.dt, lag,
                                            commanded_.delta, options_.actuator)
                       : in_flight_.predict(rollout, reference_.path(), start, s0, options_.dt);
  // The plan's delta and T are the commanded ones, the set points its rates integrate on (in the
  // car's ECU, or in the targets it is sent): the body is rolled forward with the lagged angle the
  // wheels have, but the plan starts from where they are heading. Planning from the measured
  // angle plus the rates in flight hid the gap between the two (up to rate x tau = 0.09 rad at
  // the rate limit) from the MPC, which then steered it in a second time; and a target built
  // from the measured angle never leads a lagging wheel (issue 26: the outside plant left FSG).
  x0.delta = commanded_.delta;
  x0.T = commanded_.T;
  return x0;
}

bool MpcCurv::adoptPreparedPlan(const State& x0, double s0) {
  const double length = reference_.path().length();
  PreparedPlan* best = nullptr;
  double best_distance = 1.0;
  for (PreparedPlan& p : prepared_plans_) {
    // The largest offset as a fraction of its limit: below 1 the plan may be taken.
    const double distance =
        std::max({std::abs(std::remainder(s0 - p.s0, length)) / options_.prepared_progress_m,
                  std::abs(x0.n - p.x0.n) / options_.prepared_lateral_m,
                  std::abs(wrapAngle(x0.mu - p.x0.mu)) / options_.prepared_heading_rad,
                  std::abs(x0.vx - p.x0.vx) / options_.prepared_speed_mps});
    if (distance < best_distance) {
      best = &p;
      best_distance = distance;
    }
  }
  if (best == nullptr) return false;
  std::swap(solver_, best->engine);
  std::copy(best->x.begin(), best->x.end(), x_bar_.begin());
  std::copy(best->u.begin(), best->u.end(), u_bar_.begin());
  has_solution_ = true;
  prepared_ = true;
  cold_sqp_left_ = 0;
  // Within the estimate's noise of the prepared state (the simulator's first state is its
  // prepared state plus the full plant's estimation noise) the plan is taken as it is.
  prepared_moved_ = best_distance > kPreparedAsIs;
  if (!prepared_moved_) return true;
  // Otherwise the plan and the QP's warm start are moved by the state's offset from the
  // prepared one: the car beside, behind or faster than the prepared state follows the same plan
  // that much beside, behind or faster. Re-projecting it (a rollout of its inputs from the state)
  // took the same QP iterations on FSG and costs 40 model steps.
  const StateVector offset = toVector(x0) - toVector(best->x0);
  for (int k = 0; k <= options_.horizon; ++k) {
    x_bar_[k] = State::fromVector(toVector(x_bar_[k]) + offset);
    const InputVector u = k < options_.horizon ? toVector(u_bar_[k]) : InputVector::Zero();
    solver_->setWarmPrimal(k, toVector(x_bar_[k]), u);
  }
  return true;
}

MpcCurv::StepResult MpcCurv::plan(const State& x0, double s0, bool bounded) {
  StepResult out;
  last_s_ = s0;
  int sqp_iterations = options_.sqp_iterations;
  // The fallback after a failure is the last good plan's next input, so shift it first; a plan
  // that prepare() made for this state is already where it must be.
  if (has_solution_ && !prepared_) shiftTrajectory();
  last_start_ = prepared_ ? PlanStart::Prepared : PlanStart::Continued;
  const bool moved = prepared_ && prepared_moved_;
  prepared_ = false;
  prepared_moved_ = false;
  const Input planned = u_bar_[0];
  // A step that starts the plan cold gets the larger budget: a QP started cold needs more
  // iterations than a warm one, and a budget it cannot finish in fails again.
  int budget = options_.qp_iterations_per_step;
  // So does a prepared plan moved to another state: its first QP starts from a plan that is
  // not this state's.
  if (!has_solution_ || restart_ || moved) {
    budget = std::max(budget, options_.recovery_qp_iterations_per_step);
  }
  if (!has_solution_ || (restart_ && !options_.recover_from_shifted_plan)) {
    // After a failed QP the shifted plan is a poor linearisation point (in the FSG closed loop
    // its tail had spun out, which is why the QP failed): start again from a rollout.
    initialiseTrajectory(x0);
    sqp_iterations = options_.cold_start_iterations;
    last_start_ = PlanStart::Cold;
  } else if (restart_) {
    // Bounded recovery: the shifted plan (already in x_bar_, u_bar_), the QP started cold.
    sqp_iterations = options_.recovery_sqp_iterations;
    last_start_ = PlanStart::Recovered;
  } else if (cold_sqp_left_ > 0) {
    // A cold start whose SQP iterations did not fit into its step's budget goes on here. Cut
    // short, it had left plans whose tail braked to a standstill (a car started away from its
    // prepared state on FSG, car settings), and the real-time iterations, one proximal step a
    // period, never lifted such a tail again.
    sqp_iterations += cold_sqp_left_;
  }
  const bool completing = sqp_iterations > options_.sqp_iterations;
  restart_ = false;
  x_bar_[0] = x0;
  updateProgress(s0);

  bool solved = true;
  // A later SQP iteration whose QP the budget cut off leaves the previous iterate's plan (still in
  // x_bar_, u_bar_): the step counts as solved, but the cut QP is no warm start.
  bool truncated = false;
  bounded = bounded && options_.qp_iterations_per_step > 0;
  int done = 0;
  for (int it = 0; it < sqp_iterations; ++it) {
    if (bounded) {
      const int left = budget - out.iterations;
      if (left <= 0) break;
      // An iteration of a cold start that would be cut short waits for the next step.
      if (completing && it >= options_.sqp_iterations && left < kCompletionMinimumIterations) {
        break;
      }
      OcpQpSettings capped = solver_->settings();
      capped.max_iterations = std::min(options_.qp.max_iterations, left);
      solver_->setSettings(capped);
    }
    if (!solveOnce(x0, out.iterations)) {
      solved = it > 0;
      truncated = it > 0;
      break;
    }
    ++done;
    x_bar_[0] = x0;
    updateProgress(s0);
  }
  cold_sqp_left_ = completing && solved ? std::max(0, sqp_iterations - done) : 0;
  // A moved plan is one real-time iteration from this state's: the SQP iterations a cold start
  // would do go on in the next steps, within their budgets. With real-time iterations alone a
  // flying car 0.5 m beside FSG's line was 0.51 m across from the converged run and 0.73 m behind
  // it after 2 s; with them 0.27 m and 0.33 m, as from a cold start (docs/mpc.md).
  if (moved && solved) {
    cold_sqp_left_ = std::max(0, options_.cold_start_iterations - options_.sqp_iterations);
  }
  if (solved) {
    out.u = u_bar_[0];
    out.ok = true;
    has_solution_ = true;
    failed_steps_ = 0;
    OcpQpSettings qp_settings = options_.qp;
    qp_settings.warm_start = !truncated;
    solver_->setSettings(qp_settings);
    const auto& sol = solver_->solution();
    for (int k = 1; k <= options_.horizon && !truncated; ++k) {
      const auto& sk = sol.stages[k];
      out.max_slack = std::max({out.max_slack, sk.slack_ubx.maxCoeff(), sk.slack_lbx.maxCoeff(),
                                sk.slack_ug.maxCoeff(), sk.slack_lg.maxCoeff()});
    }
  } else {
    ++failed_steps_;
    out.u = has_solution_ ? planned : brakingInput(x0);
    out.ok = false;
    restart_ = true;
    // The failed iterate is no warm start: the next QP starts cold from the shifted plan.
    OcpQpSettings qp_settings = options_.qp;
    qp_settings.warm_start = false;
    solver_->setSettings(qp_settings);
    if (failed_steps_ > options_.max_fallback_steps) restartPlan();
  }
  return out;
}

void MpcCurv::continueCommandsOf(const MpcCurv& previous) {
  if (previous.options_.delay_steps != options_.delay_steps) {
    throw std::invalid_argument("continueCommandsOf: the controllers' delay steps differ");
  }
  commanded_ = previous.commanded_;
  has_commanded_ = previous.has_commanded_;
  in_flight_ = previous.in_flight_;
  // The car's grip does not change with its line: what was learnt carries over (to a
  // controller of the same car and believed grip, as the car binary's next line is).
  if (grip_observer_ && previous.grip_observer_ &&
      previous.options_.grip_scale == options_.grip_scale && previous.options_.dt == options_.dt &&
      previous.options_.model == options_.model) {
    *grip_observer_ = *previous.grip_observer_;
    believeGrip(grip_observer_->belief());
  }
}

void MpcCurv::prepare(const CarState& expected) {
  prepare(std::vector<CarState>{expected});
}

void MpcCurv::prepare(const std::vector<CarState>& expected) {
  reset();
  prepared_plans_.clear();
  for (const CarState& car : expected) {
    double s0 = 0.0;
    const State measured = toPathState(car, s0);
    commanded_ = {measured.delta, measured.T};
    const State x0 = planStart(measured, s0);
    // Start-up: nothing is waiting for this plan, so it is not capped.
    if (plan(x0, s0, false).ok) {
      PreparedPlan prepared;
      prepared.x0 = x0;
      prepared.s0 = s0;
      prepared.x = x_bar_;
      prepared.u = u_bar_;
      prepared.engine = std::move(solver_);
      prepared_plans_.push_back(std::move(prepared));
      solver_ = makeMpcQpEngine(options_.horizon, options_.qp, options_.qp_kernel);
    }
    // Nothing was sent: the commands and the steps in flight stay as they were.
    has_commanded_ = false;
    in_flight_.clear();
    restartPlan();
  }
  prepared_pending_ = !prepared_plans_.empty();
}

ControlOutput MpcCurv::control(const CarState& state) {
  const auto start = std::chrono::steady_clock::now();
  double s0 = 0.0;
  const State measured = toPathState(state, s0);
  if (grip_observer_) {
    grip_observer_->add(state);
    believeGrip(grip_observer_->belief());
  }
  if (!has_commanded_) {
    // Nothing sent yet: take the actuators to be at their command.
    commanded_ = {measured.delta, measured.T};
    has_commanded_ = true;
  }
  const State x0 = planStart(measured, s0);
  if (prepared_pending_) {
    // The plans were made for the first state only.
    prepared_pending_ = false;
    if (!has_solution_) adoptPreparedPlan(x0, s0);
  }
  // Every reply is bounded, the first too: a cold start gets the recovery budget.
  const StepResult result = plan(x0, s0, true);

  ControlOutput out;
  out.u = result.u;
  out.ok = result.ok;
  out.iterations = result.iterations;
  out.max_slack = result.max_slack;
  in_flight_.push(out.u);
  const VehicleParams& p = vehicle_;
  const double steer = std::clamp(out.u.steer_rate, -p.steering_rate_max, p.steering_rate_max);
  const double throttle =
      std::clamp(out.u.throttle_rate, -p.throttle_rate_max, p.throttle_rate_max);
  commanded_.delta =
      std::clamp(commanded_.delta + options_.dt * steer, -p.steering_max, p.steering_max);
  commanded_.T = std::clamp(commanded_.T + options_.dt * throttle, p.throttle_min, p.throttle_max);
  out.has_targets = true;
  out.delta_target = commanded_.delta;
  out.T_target = commanded_.T;
  out.s_reference = s0;
  out.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace pitwall
