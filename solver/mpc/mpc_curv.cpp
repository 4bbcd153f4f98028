#include "solver/mpc/mpc_curv.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "solver/model/constraints.hpp"
#include "solver/model/jet.hpp"
#include "solver/mpc/rk4_step.hpp"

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

double wrapAngle(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

template <typename Vec>
State stateFrom(const Vec& v) {
  return {v[0], v[1], v[2], v[3], v[4], v[5], v[6]};
}

VehicleParams withGripScale(VehicleParams v, double grip_scale) {
  if (!(grip_scale > 0.0 && grip_scale <= 1.5)) {
    throw std::invalid_argument("MpcOptions::grip_scale must be in (0, 1.5]");
  }
  v.tire_front.D *= grip_scale;
  v.tire_rear.D *= grip_scale;
  return v;
}

VehicleParams withWheelInertia(VehicleParams v, bool on) {
  v.rotating_mass = on ? v.plant.equivalentWheelMass() : 0.0;
  return v;
}

}  // namespace

MpcCurv::MpcCurv(const VehicleParams& vehicle, const ReferencePath& reference,
                 const MpcOptions& options)
    : vehicle_(withWheelInertia(withGripScale(vehicle, options.grip_scale),
                                options.model_wheel_inertia)),
      speed_scale_(std::sqrt(options.grip_scale)),
      reference_(reference),
      options_(options),
      qp_(options.horizon),
      solver_(makeMpcQpEngine(options.horizon, options.qp, options.qp_kernel)),
      x_bar_(static_cast<size_t>(options.horizon + 1)),
      u_bar_(static_cast<size_t>(options.horizon)),
      s_bar_(static_cast<size_t>(options.horizon + 1)),
      in_flight_(options.delay_steps) {}

void MpcCurv::reset() {
  initialised_ = false;
  in_flight_.clear();
  has_commanded_steering_ = false;
  restartPlan();
}

void MpcCurv::restartPlan() {
  has_solution_ = false;
  restart_ = false;
  failed_steps_ = 0;
  OcpQpSettings qp_settings = options_.qp;
  qp_settings.warm_start = false;
  solver_->setSettings(qp_settings);
}

State MpcCurv::toPathState(const CarState& state, double& s) const {
  const Track& path = reference_.path();
  const Eigen::Vector2d p(state.x, state.y);
  const Track::Frenet f =
      has_solution_ ? path.project(p, s_bar_[1], options_.projection_window_m) : path.project(p);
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

void MpcCurv::initialiseTrajectory(const State& x0) {
  // A rollout of a plausible driver rather than of zero input: steer towards the path's
  // kinematic angle and drive towards the speed profile with half the grip. With zero input a
  // car at v_x,min rolls backwards within the horizon (drag and rolling resistance), which puts
  // the first linearisation where the slip angles are meaningless and the cold QP fails.
  const VehicleParams& p = vehicle_;
  const Track& path = reference_.path();
  const double throttle = 0.5 * std::min(frictionThrottleLimit(p), p.throttle_max);
  double s = last_s_;
  x_bar_[0] = x0;
  for (int k = 0; k < options_.horizon; ++k) {
    const State& xk = x_bar_[k];
    const double kappa = path.curvature(s);
    const double steer_target =
        std::clamp(std::atan(p.wheelbase() * kappa), -p.steering_max, p.steering_max);
    const double throttle_target = xk.vx < reference_.speedLimit(s) ? throttle : -throttle;
    u_bar_[k] = {std::clamp((steer_target - xk.delta) / options_.dt, -p.steering_rate_max,
                            p.steering_rate_max),
                 std::clamp((throttle_target - xk.T) / options_.dt, -p.throttle_rate_max,
                            p.throttle_rate_max)};
    const auto step = rk4Step(p, xk, u_bar_[k], kappa, options_.dt);
    x_bar_[k + 1] = step.next;
    x_bar_[k + 1].vx = std::max(x_bar_[k + 1].vx, p.vx_min);
    s += std::max(step.progress, 0.0);
  }
}

void MpcCurv::shiftTrajectory() {
  const int n = options_.horizon;
  for (int k = 0; k < n; ++k) x_bar_[k] = x_bar_[k + 1];
  for (int k = 0; k + 1 < n; ++k) u_bar_[k] = u_bar_[k + 1];
  // The last stage repeats its predecessor's input: the cheapest consistent guess.
  const Track& path = reference_.path();
  const auto step =
      rk4Step(vehicle_, x_bar_[n - 1], u_bar_[n - 1], path.curvature(s_bar_[n]), options_.dt);
  x_bar_[n] = step.next;
  solver_->shiftSolution();
}

void MpcCurv::buildQp(const State& x0) {
  using J9 = Jet<kNx + kNu>;
  using J7 = Jet<kNx>;
  const VehicleParams& p = vehicle_;
  const MpcWeights& w = p.mpc_weights;
  const Track& path = reference_.path();
  const int n = options_.horizon;
  const double throttle_limit = frictionThrottleLimit(p);
  qp_.x0 = toVector(x0);

  for (int k = 0; k <= n; ++k) {
    auto& st = qp_.stages[k];
    const State& xb = x_bar_[k];
    const double s = s_bar_[k];
    const double kappa = path.curvature(s);
    const StateVector xv = toVector(xb);

    // Cost terms on the state, expanded around x_bar (Gauss-Newton for beta, linear progress).
    const ModelState<J7> xj{J7::variable(xb.n, 0),  J7::variable(xb.mu, 1),
                            J7::variable(xb.vx, 2), J7::variable(xb.vy, 3),
                            J7::variable(xb.r, 4),  J7::variable(xb.delta, 5),
                            J7::variable(xb.T, 6)};
    const J7 sdot = progressRate(xj, kappa);
    const J7 beta = sideslipMismatch(p, xj);
    st.Q.setZero();
    st.Q(0, 0) = 2.0 * w.lateral_deviation;
    st.Q(1, 1) = 2.0 * w.heading_deviation;
    st.Q.noalias() += (2.0 * w.slip_angle) * beta.g * beta.g.transpose();
    st.Q.diagonal().array() += 2.0 * options_.state_proximal_weight;
    if (k == n && options_.terminal_speed_constraint) {
      st.Q(0, 0) += 2.0 * options_.terminal_lateral_weight;
      st.Q(1, 1) += 2.0 * options_.terminal_heading_weight;
    }
    st.q = -options_.dt * sdot.g + (2.0 * w.slip_angle * (beta.v - beta.g.dot(xv))) * beta.g -
           (2.0 * options_.state_proximal_weight) * xv;

    // Constraints on x_k (stage 0 is the measured state: nothing to constrain there).
    st.nbx = 0;
    st.ng = 0;
    if (k > 0) {
      st.nbx = 3;
      st.idxbx = {5, 6, 2};
      st.lbx[kBoxSteer] = -p.steering_max;
      st.ubx[kBoxSteer] = p.steering_max;
      // A driver command beyond the friction limit only spins or locks the wheels: plan within it.
      st.lbx[kBoxThrottle] = std::max(p.throttle_min, -throttle_limit);
      st.ubx[kBoxThrottle] = std::min(p.throttle_max, throttle_limit);
      st.lbx[kBoxSpeed] = p.vx_min;
      // The car's own speed limit holds along the whole plan, as in the LTO whose profile the
      // terminal bound comes from: without it the closed loop outran the LTO on IMS's straights.
      st.ubx[kBoxSpeed] = (k == n && options_.terminal_speed_constraint)
                              ? std::min(p.vx_max, (1.0 - options_.terminal_speed_margin) *
                                                       speed_scale_ * reference_.speedLimit(s))
                              : p.vx_max;
      // v_x >= v_x,min stays hard: below it the slip angles (atan(./v_x)) lose meaning and the
      // linearisation with them; the terminal upper bound is what the slack is for.
      // The throttle box is soft because it is also a friction row: a measured T past the
      // friction limit (noise, or the plant's own start) must not make the QP infeasible.
      st.soft_bx = {false, true, k == n};
      st.z_bx.setZero();
      st.Z_bx.setZero();
      st.z_bx[kBoxThrottle] = options_.friction_slack_l1;
      st.Z_bx[kBoxThrottle] = options_.friction_slack_l2;
      st.z_bx[kBoxSpeed] = options_.speed_slack_l1;
      st.Z_bx[kBoxSpeed] = options_.speed_slack_l2;

      // The widths are distances to the edges across the track; a car on the race line at
      // heading mu to it is at mu + offset to the edges, and a step n along the line's normal
      // moves it n cos(offset) across the track.
      const double edge_offset = reference_.edgeHeadingOffset(s);
      ModelState<J7> across = xj;
      across.n = xj.n * std::cos(edge_offset);
      across.mu = xj.mu + edge_offset;
      const auto track = trackConstraints(p, across);
      const double w_left = path.widthLeft(s) - options_.track_margin_m;
      const double w_right = path.widthRight(s) - options_.track_margin_m;
      const double widths[kTrackRows] = {w_left, w_left, w_right, w_right};
      const auto forces = modelForces(p, xj);
      const auto ellipse = frictionEllipse(p, forces);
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
      // The ellipse as a norm, sqrt(e) <= 1: its linearisation is the tangent of the ellipse in
      // the direction of the current force, exact where the plan uses all the grip. The squared
      // form e <= 1 linearises to a cut (1 + e_bar) / (2 sqrt(e_bar)) times further out, which
      // lets a real-time iteration plan several times the available grip at small forces.
      // The lateral-force rows and the throttle box bound the two force components on their own
      // (both exact or nearly linear in the state), so a cut pointing the wrong way cannot.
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
    if (k == n) break;

    // Dynamics: x_{k+1} = A x + B u + b, the RK4 step linearised at (x_bar, u_bar).
    const Input& ub = u_bar_[k];
    const ModelState<J9> xz{J9::variable(xb.n, 0),  J9::variable(xb.mu, 1),
                            J9::variable(xb.vx, 2), J9::variable(xb.vy, 3),
                            J9::variable(xb.r, 4),  J9::variable(xb.delta, 5),
                            J9::variable(xb.T, 6)};
    const ModelInput<J9> uz{J9::variable(ub.steer_rate, 7), J9::variable(ub.throttle_rate, 8)};
    const auto next = rk4Step(p, xz, uz, kappa, options_.dt).next.toArray();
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
}

bool MpcCurv::solveOnce(const State& x0, int& iterations) {
  buildQp(x0);
  const OcpQpInfo& info = solver_->solve(qp_);
  iterations += info.iterations;
  const bool usable =
      info.status == OcpQpStatus::Solved ||
      (info.status == OcpQpStatus::MaxIterations && info.equality < 1e-6 && info.inequality < 1e-4);
  if (!usable) return false;
  const auto& sol = solver_->solution();
  for (int k = 0; k <= options_.horizon; ++k) {
    const State xk = stateFrom(sol.stages[k].x);
    x_bar_[k] = xk;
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

ControlOutput MpcCurv::control(const CarState& state) {
  const auto start = std::chrono::steady_clock::now();
  ControlOutput out;
  double s0 = 0.0;
  const State measured = toPathState(state, s0);
  const double lag = steeringLag();
  if (lag > 0.0 && !has_commanded_steering_) {
    // Nothing sent yet: take the wheels to be at their command.
    commanded_steering_ = measured.delta;
    has_commanded_steering_ = true;
  }
  State x0 = lag > 0.0 ? in_flight_.predict(vehicle_, reference_.path(), measured, s0, options_.dt,
                                            lag, commanded_steering_)
                       : in_flight_.predict(vehicle_, reference_.path(), measured, s0, options_.dt);
  // The plan's delta is the commanded angle, the one its rates integrate on in the ECU: the body
  // is rolled forward with the lagged angle the wheels have, but the plan starts from where the
  // wheels are heading. Planning from the measured angle plus the rates in flight hid the gap
  // between the two (up to rate x tau = 0.09 rad at the rate limit) from the MPC, which then
  // steered it in a second time.
  if (lag > 0.0) x0.delta = commanded_steering_;
  last_s_ = s0;
  int sqp_iterations = options_.sqp_iterations;
  // The fallback after a failure is the last good plan's next input, so shift it first.
  if (has_solution_) shiftTrajectory();
  const Input planned = u_bar_[0];
  // The first call (or the one after reset()) initialises the plan before the car drives off: it
  // is not bounded by the per-step cap. A restart after failures while driving is.
  const bool bounded = options_.qp_iterations_per_step > 0 && initialised_;
  // A step that restarts the plan after a failure gets the larger recovery budget: a QP started
  // cold needs more iterations than a warm one, and a budget it cannot finish in fails again.
  int budget = options_.qp_iterations_per_step;
  if (!has_solution_ || restart_) {
    budget = std::max(budget, options_.recovery_qp_iterations_per_step);
  }
  if (!has_solution_ || (restart_ && !options_.recover_from_shifted_plan)) {
    // After a failed QP the shifted plan is a poor linearisation point (in the FSG closed loop
    // its tail had spun out, which is why the QP failed): start again from a rollout.
    initialiseTrajectory(x0);
    sqp_iterations = options_.cold_start_iterations;
  } else if (restart_) {
    // Bounded recovery: the shifted plan (already in x_bar_, u_bar_), the QP started cold.
    sqp_iterations = options_.recovery_sqp_iterations;
  }
  restart_ = false;
  x_bar_[0] = x0;
  updateProgress(s0);

  bool solved = true;
  // A later SQP iteration whose QP the budget cut off leaves the previous iterate's plan (still in
  // x_bar_, u_bar_): the step counts as solved, but the cut QP is no warm start.
  bool truncated = false;
  for (int it = 0; it < sqp_iterations; ++it) {
    if (bounded) {
      const int left = budget - out.iterations;
      if (left <= 0) break;
      OcpQpSettings capped = solver_->settings();
      capped.max_iterations = std::min(options_.qp.max_iterations, left);
      solver_->setSettings(capped);
    }
    if (!solveOnce(x0, out.iterations)) {
      solved = it > 0;
      truncated = it > 0;
      break;
    }
    x_bar_[0] = x0;
    updateProgress(s0);
  }
  if (solved) {
    out.u = u_bar_[0];
    has_solution_ = true;
    initialised_ = true;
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
  in_flight_.push(out.u);
  if (lag > 0.0) {
    commanded_steering_ = std::clamp(commanded_steering_ + options_.dt * out.u.steer_rate,
                                     -vehicle_.steering_max, vehicle_.steering_max);
  }
  out.s_reference = s0;
  out.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace pitwall
