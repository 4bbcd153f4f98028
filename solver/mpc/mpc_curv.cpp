#include "solver/mpc/mpc_curv.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "solver/model/constraints.hpp"
#include "solver/model/jet.hpp"
#include "solver/mpc/rk4_step.hpp"

namespace pitwall {
namespace {

constexpr int kTrackRows = kTrackConstraints;
constexpr int kFrictionRows = kFrictionConstraints;
constexpr int kSlipRows = 2;
constexpr int kBoxSteer = 0;  // positions in idxbx
constexpr int kBoxThrottle = 1;
constexpr int kBoxSpeed = 2;
constexpr double kNoBound = std::numeric_limits<double>::infinity();

// Slip angle at which sin(C atan(B alpha)) peaks.
double peakSlipAngle(const TireParams& t) {
  return std::tan(0.5 * 3.14159265358979323846 / std::abs(t.C)) / t.B;
}

double wrapAngle(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

template <typename Vec>
State stateFrom(const Vec& v) {
  return {v[0], v[1], v[2], v[3], v[4], v[5], v[6]};
}

}  // namespace

MpcCurv::MpcCurv(const VehicleParams& vehicle, const ReferencePath& reference,
                 const MpcOptions& options)
    : vehicle_(vehicle),
      reference_(reference),
      options_(options),
      qp_(options.horizon),
      solver_(options.horizon, options.qp),
      x_bar_(static_cast<size_t>(options.horizon + 1)),
      u_bar_(static_cast<size_t>(options.horizon)),
      s_bar_(static_cast<size_t>(options.horizon + 1)) {}

void MpcCurv::reset() {
  has_solution_ = false;
  failed_steps_ = 0;
  OcpQpSettings qp_settings = options_.qp;
  qp_settings.warm_start = false;
  solver_.setSettings(qp_settings);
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
  const Track& path = reference_.path();
  double s = last_s_;
  x_bar_[0] = x0;
  for (int k = 0; k < options_.horizon; ++k) {
    u_bar_[k] = Input{};
    const auto step = rk4Step(vehicle_, x_bar_[k], u_bar_[k], path.curvature(s), options_.dt);
    x_bar_[k + 1] = step.next;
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
  solver_.shiftSolution();
}

void MpcCurv::buildQp(const State& x0) {
  using J9 = Jet<kNx + kNu>;
  using J7 = Jet<kNx>;
  const VehicleParams& p = vehicle_;
  const MpcWeights& w = p.mpc_weights;
  const Track& path = reference_.path();
  const int n = options_.horizon;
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
    st.q = -options_.dt * sdot.g + (2.0 * w.slip_angle * (beta.v - beta.g.dot(xv))) * beta.g -
           (2.0 * options_.state_proximal_weight) * xv;

    // Constraints on x_k (stage 0 is the measured state: nothing to constrain there).
    st.nbx = 0;
    st.ng = 0;
    if (k > 0) {
      st.nbx = 3;
      st.idxbx = {5, 6, 2, 0, 0, 0, 0};
      st.lbx[kBoxSteer] = -p.steering_max;
      st.ubx[kBoxSteer] = p.steering_max;
      st.lbx[kBoxThrottle] = p.throttle_min;
      st.ubx[kBoxThrottle] = p.throttle_max;
      st.lbx[kBoxSpeed] = p.vx_min;
      st.ubx[kBoxSpeed] =
          (k == n && options_.terminal_speed_constraint) ? reference_.speedLimit(s) : kNoBound;
      // v_x >= v_x,min stays hard: below it the slip angles (atan(./v_x)) lose meaning and the
      // linearisation with them; the terminal upper bound is what the slack is for.
      st.soft_bx = {false, false, k == n, false, false, false, false};
      st.z_bx.setZero();
      st.Z_bx.setZero();
      st.z_bx[kBoxSpeed] = options_.speed_slack_l1;
      st.Z_bx[kBoxSpeed] = options_.speed_slack_l2;

      const auto track = trackConstraints(p, xj);
      const double widths[kTrackRows] = {path.widthLeft(s), path.widthLeft(s), path.widthRight(s),
                                         path.widthRight(s)};
      const auto forces = modelForces(p, xj);
      const auto friction = frictionEllipse(p, forces);
      const int slip_rows = options_.slip_angle_constraint ? kSlipRows : 0;
      st.ng = kTrackRows + kFrictionRows + slip_rows;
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
      for (int i = 0; i < kFrictionRows; ++i) {
        const int row = kTrackRows + i;
        st.C.row(row) = friction[i].g.transpose();
        st.lg[row] = -kNoBound;
        st.ug[row] = 1.0 - friction[i].v + friction[i].g.dot(xv);
        st.soft_g[row] = true;
        st.z_g[row] = options_.friction_slack_l1;
        st.Z_g[row] = options_.friction_slack_l2;
      }
      // The ellipse bounds the force, and the Pacejka curve reaches each force below its peak
      // twice: once on the stable side of the peak slip angle and once past it, where the car
      // spins. Keeping both slip angles below the peak rules out the second branch.
      const J7 alphas[kSlipRows] = {forces.alpha_front, forces.alpha_rear};
      const double peaks[kSlipRows] = {peakSlipAngle(p.tire_front), peakSlipAngle(p.tire_rear)};
      for (int i = 0; i < slip_rows; ++i) {
        const int row = kTrackRows + kFrictionRows + i;
        st.C.row(row) = alphas[i].g.transpose();
        const double offset = alphas[i].g.dot(xv) - alphas[i].v;
        st.lg[row] = -peaks[i] + offset;
        st.ug[row] = peaks[i] + offset;
        st.soft_g[row] = true;
        st.z_g[row] = options_.friction_slack_l1;
        st.Z_g[row] = options_.friction_slack_l2;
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
    st.R(0, 0) = 2.0 * w.steering_rate;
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
  const OcpQpInfo& info = solver_.solve(qp_);
  iterations += info.iterations;
  const bool usable =
      info.status == OcpQpStatus::Solved ||
      (info.status == OcpQpStatus::MaxIterations && info.equality < 1e-6 && info.inequality < 1e-4);
  if (!usable) return false;
  const auto& sol = solver_.solution();
  for (int k = 0; k <= options_.horizon; ++k) {
    const State xk = stateFrom(sol.stages[k].x);
    x_bar_[k] = xk;
    if (k < options_.horizon) u_bar_[k] = inputFromVector(sol.stages[k].u);
  }
  return true;
}

Input MpcCurv::fallbackInput(const State& x0) const {
  if (has_solution_) return u_bar_[0];
  // No plan yet: centre the steering and brake, both at their maximum rates.
  const VehicleParams& p = vehicle_;
  const double steer =
      std::clamp(-x0.delta / options_.dt, -p.steering_rate_max, p.steering_rate_max);
  const double brake =
      std::clamp((p.throttle_min - x0.T) / options_.dt, -p.throttle_rate_max, p.throttle_rate_max);
  return {steer, brake};
}

ControlOutput MpcCurv::control(const CarState& state) {
  const auto start = std::chrono::steady_clock::now();
  ControlOutput out;
  double s0 = 0.0;
  const State x0 = toPathState(state, s0);
  last_s_ = s0;
  int sqp_iterations = options_.sqp_iterations;
  if (!has_solution_) {
    initialiseTrajectory(x0);
    sqp_iterations = options_.cold_start_iterations;
  } else {
    shiftTrajectory();
  }
  x_bar_[0] = x0;
  updateProgress(s0);

  bool solved = true;
  for (int it = 0; it < sqp_iterations && solved; ++it) {
    solved = solveOnce(x0, out.iterations);
    if (solved) {
      x_bar_[0] = x0;
      updateProgress(s0);
    }
  }
  if (solved) {
    out.u = u_bar_[0];
    has_solution_ = true;
    failed_steps_ = 0;
    OcpQpSettings qp_settings = options_.qp;
    qp_settings.warm_start = true;
    solver_.setSettings(qp_settings);
    const auto& sol = solver_.solution();
    for (int k = 1; k <= options_.horizon; ++k) {
      const auto& sk = sol.stages[k];
      out.max_slack = std::max({out.max_slack, sk.slack_ubx.maxCoeff(), sk.slack_lbx.maxCoeff(),
                                sk.slack_ug.maxCoeff(), sk.slack_lg.maxCoeff()});
    }
  } else {
    ++failed_steps_;
    out.u = fallbackInput(x0);
    out.ok = false;
    if (failed_steps_ > options_.max_fallback_steps) reset();
  }
  out.s_reference = s0;
  out.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace pitwall
