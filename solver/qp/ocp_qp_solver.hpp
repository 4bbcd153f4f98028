#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "solver/qp/ocp_qp.hpp"
#include "solver/qp/ocp_qp_info.hpp"
#include "solver/qp/ocp_qp_rows.hpp"
#include "solver/qp/ocp_qp_settings.hpp"
#include "solver/qp/ocp_qp_solution.hpp"
#include "solver/qp/riccati_recursion.hpp"

namespace pitwall {

// Primal-dual interior-point solver (Mehrotra predictor-corrector) for OcpQp. Each Newton system
// is solved by a Riccati recursion over the stages, so one iteration costs O(N (nx + nu)^3).
// Everything is sized in the constructor: solve() performs no heap allocation.
template <int NX, int NU, int NG = 8, int NBX = NX>
class OcpQpSolver {
 public:
  using Qp = OcpQp<NX, NU, NG, NBX>;
  using Stage = OcpQpStage<NX, NU, NG, NBX>;
  using Solution = OcpQpSolution<NX, NU, NG, NBX>;

  explicit OcpQpSolver(int horizon_steps, const OcpQpSettings& settings = {})
      : horizon_(checkedHorizon(horizon_steps)),
        settings_(settings),
        bounds_(stageCount()),
        vars_(stageCount()),
        step_(stageCount()),
        affine_(stageCount()),
        residuals_(stageCount()),
        eliminations_(stageCount()),
        systems_(stageCount()),
        newton_(stageCount()),
        complementarity_rhs_(stageCount()),
        riccati_(horizon_steps) {
    solution_.stages.resize(stageCount());
  }

  int horizon() const { return horizon_; }
  const OcpQpSettings& settings() const { return settings_; }
  void setSettings(const OcpQpSettings& settings) { settings_ = settings; }

  // Solves qp (whose horizon must equal the solver's). The result stays in solution() and is the
  // warm start of the next solve when settings().warm_start is set. Defined below the class, not
  // in it, so that a file can use an instance compiled elsewhere (`extern template`,
  // tests/unit/qp/ocp_qp_test_solvers.hpp): one instance costs 10-15 s of a core to compile.
  const OcpQpInfo& solve(const Qp& qp);

  const Solution& solution() const { return solution_; }
  const OcpQpInfo& info() const { return info_; }

  // Advances the stored solution by one stage (the MPC shift): stage k takes stage k + 1's
  // values, the last input and terminal state are repeated. Use before a warm-started solve.
  void shiftSolution() {
    auto& stages = solution_.stages;
    const auto n = static_cast<std::size_t>(horizon_);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      stages[k].x = stages[k + 1].x;
      stages[k].u = stages[k + 1].u;
      stages[k].pi = stages[k + 1].pi;
      vars_[k].lam = vars_[k + 1].lam;
    }
    stages[n - 1].x = stages[n].x;
  }

  // Replaces the stored primal of stage k (the warm start's point; its multipliers stay): for a
  // plan moved to another initial state before a warm-started solve.
  void setWarmPrimal(int k, const Eigen::Matrix<double, NX, 1>& x,
                     const Eigen::Matrix<double, NU, 1>& u) {
    auto& stage = solution_.stages.at(static_cast<std::size_t>(k));
    stage.x = x;
    stage.u = k < horizon_ ? u : Eigen::Matrix<double, NU, 1>::Zero();
  }

 private:
  using Layout = ocp_qp_detail::RowLayout<NX, NU, NG, NBX>;
  using RowArray = typename Layout::RowArray;
  using SideArray = typename Layout::SideArray;
  using Riccati = ocp_qp_detail::RiccatiRecursion<NX, NU>;
  using VectorX = Eigen::Matrix<double, NX, 1>;
  using VectorU = Eigen::Matrix<double, NU, 1>;
  using MatrixXX = Eigen::Matrix<double, NX, NX>;
  using MatrixXU = Eigen::Matrix<double, NX, NU>;

  static constexpr int kRows = Layout::kRows;

  // Bounds in fixed-size form; `active` is 1 for each side that exists (finite bound, soft row
  // for the slack sides) and 0 otherwise, so the iteration can run branch-free over all sides.
  struct StageBounds {
    RowArray lower = RowArray::Zero();
    RowArray upper = RowArray::Zero();
    RowArray z = RowArray::Zero();
    RowArray Z = RowArray::Zero();
    SideArray active = SideArray::Zero();
  };

  // One stage of an iterate, or of a step (then every member is a difference).
  struct StageVariables {
    VectorX x = VectorX::Zero();
    VectorU u = VectorU::Zero();
    VectorX pi = VectorX::Zero();
    SideArray t = SideArray::Ones();  // interior-point slack of each side
    SideArray lam = SideArray::Zero();
    RowArray sl = RowArray::Zero();  // soft slacks
    RowArray su = RowArray::Zero();
  };

  struct StageResiduals {
    VectorX stat_x = VectorX::Zero();
    VectorU stat_u = VectorU::Zero();
    VectorX dynamics = VectorX::Zero();
    SideArray sides = SideArray::Zero();  // side value - t
    RowArray stat_sl = RowArray::Zero();
    RowArray stat_su = RowArray::Zero();
  };

  // Quantities of the per-stage elimination of t, lam and the soft slacks from the Newton system.
  struct StageElimination {
    SideArray inv_t = SideArray::Ones();
    SideArray w = SideArray::Zero();  // lam / t
    // soft / (Z + w + w_slack) per side: how a soft row's slack step follows the row's step
    // (0 on hard rows). Kept as the reciprocal so the two steps per iteration only multiply.
    RowArray gain_l = RowArray::Zero();
    RowArray gain_u = RowArray::Zero();
    RowArray row_weight = RowArray::Zero();
    RowArray rhs_sl = RowArray::Zero();
    RowArray rhs_su = RowArray::Zero();
  };

  struct StageDynamics {
    const Qp& qp;
    const MatrixXX& A(int k) const { return qp.stages[static_cast<std::size_t>(k)].A; }
    const MatrixXU& B(int k) const { return qp.stages[static_cast<std::size_t>(k)].B; }
  };

  static int checkedHorizon(int horizon_steps) {
    if (horizon_steps < 1) throw std::invalid_argument("OcpQpSolver: horizon must be >= 1");
    return horizon_steps;
  }

  std::size_t stageCount() const { return static_cast<std::size_t>(horizon_ + 1); }
  bool isTerminal(std::size_t k) const { return k == static_cast<std::size_t>(horizon_); }

  template <typename Bound>
  static bool hasNan(const Bound& bound) {
    return bound.array().isNaN().any();
  }

  bool isValid(const Qp& qp) const {
    if (qp.horizon() != horizon_ || !qp.x0.allFinite()) return false;
    for (std::size_t k = 0; k < stageCount(); ++k) {
      const Stage& s = qp.stages[k];
      if (s.nbx < 0 || s.nbx > NBX || s.ng < 0 || s.ng > NG) return false;
      if (!s.Q.allFinite() || !s.q.allFinite() || !s.C.allFinite()) return false;
      if (hasNan(s.lbx) || hasNan(s.ubx) || hasNan(s.lg) || hasNan(s.ug)) return false;
      if (!isTerminal(k)) {
        if (!s.S.allFinite() || !s.R.allFinite() || !s.r.allFinite() || !s.A.allFinite() ||
            !s.B.allFinite() || !s.b.allFinite() || !s.D.allFinite()) {
          return false;
        }
        if (hasNan(s.lbu) || hasNan(s.ubu) || (s.lbu.array() > s.ubu.array()).any()) return false;
      }
      for (int i = 0; i < s.nbx; ++i) {
        const int index = s.idxbx[static_cast<std::size_t>(i)];
        if (index < 0 || index >= NX) return false;
        if (!isValidRow(s.lbx(i), s.ubx(i), s.soft_bx[static_cast<std::size_t>(i)], s.z_bx(i),
                        s.Z_bx(i))) {
          return false;
        }
      }
      for (int i = 0; i < s.ng; ++i) {
        if (!isValidRow(s.lg(i), s.ug(i), s.soft_g[static_cast<std::size_t>(i)], s.z_g(i),
                        s.Z_g(i))) {
          return false;
        }
      }
    }
    return true;
  }

  // A hard row with lb > ub is infeasible by construction; a soft one just pays for it. Negative
  // penalties would make the slack problem unbounded.
  static bool isValidRow(double lower, double upper, bool soft, double z, double Z) {
    if (!soft) return lower <= upper;
    return std::isfinite(z) && std::isfinite(Z) && z >= 0.0 && Z >= 0.0;
  }

  void prepareBounds(const Qp& qp) {
    active_sides_ = 0;
    for (std::size_t k = 0; k < stageCount(); ++k) {
      const Stage& s = qp.stages[k];
      StageBounds& bounds = bounds_[k];
      bounds = StageBounds{};
      if (!isTerminal(k)) {
        for (int i = 0; i < NU; ++i) {
          setRow(bounds, Layout::kInput + i, s.lbu(i), s.ubu(i), false, 0.0, 0.0);
        }
      }
      for (int i = 0; i < s.nbx; ++i) {
        setRow(bounds, Layout::kState + i, s.lbx(i), s.ubx(i),
               s.soft_bx[static_cast<std::size_t>(i)], s.z_bx(i), s.Z_bx(i));
      }
      for (int i = 0; i < s.ng; ++i) {
        setRow(bounds, Layout::kGeneral + i, s.lg(i), s.ug(i),
               s.soft_g[static_cast<std::size_t>(i)], s.z_g(i), s.Z_g(i));
      }
      active_sides_ += static_cast<int>(bounds.active.sum());
    }
  }

  static void setRow(StageBounds& bounds, int row, double lower, double upper, bool soft, double z,
                     double Z) {
    if (std::isfinite(lower)) {
      bounds.lower(row) = lower;
      bounds.active(Layout::kLower + row) = 1.0;
      if (soft) bounds.active(Layout::kLowerSlack + row) = 1.0;
    }
    if (std::isfinite(upper)) {
      bounds.upper(row) = upper;
      bounds.active(Layout::kUpper + row) = 1.0;
      if (soft) bounds.active(Layout::kUpperSlack + row) = 1.0;
    }
    if (soft) {
      bounds.z(row) = z;
      bounds.Z(row) = Z;
    }
  }

  // Primal point (cold: zero; warm: the stored solution), then every slack is pushed at least
  // `floor` into the interior and each multiplier set so that lam * t = mu0.
  void initialize(const Qp& qp, bool warm) {
    const double floor = warm ? settings_.warm_slack : settings_.initial_slack;
    const double mu0 = warm ? settings_.warm_mu : settings_.initial_mu;
    for (std::size_t k = 0; k < stageCount(); ++k) {
      StageVariables& v = vars_[k];
      const StageBounds& bounds = bounds_[k];
      if (warm) {
        v.x = solution_.stages[k].x;
        v.u = solution_.stages[k].u;
        v.pi = solution_.stages[k].pi;
      } else {
        v.x.setZero();
        v.u.setZero();
        v.pi.setZero();
      }
      if (k == 0) v.x = qp.x0;
      if (isTerminal(k)) v.u.setZero();
      const RowArray rows = ocp_qp_detail::evaluateRows(qp.stages[k], isTerminal(k), v.x, v.u);
      const auto soft_l = bounds.active.template segment<kRows>(Layout::kLowerSlack);
      const auto soft_u = bounds.active.template segment<kRows>(Layout::kUpperSlack);
      v.sl = soft_l * ((bounds.lower - rows).max(0.0) + floor);
      v.su = soft_u * ((rows - bounds.upper).max(0.0) + floor);
      SideArray values;
      values.template segment<kRows>(Layout::kLower) = rows + v.sl - bounds.lower;
      values.template segment<kRows>(Layout::kUpper) = bounds.upper + v.su - rows;
      values.template segment<kRows>(Layout::kLowerSlack) = v.sl;
      values.template segment<kRows>(Layout::kUpperSlack) = v.su;
      const SideArray& active = bounds.active;
      v.t = active * values.max(floor) + (1.0 - active);
      if (warm && settings_.warm_start_duals) {
        v.lam = active * v.lam.max(mu0 / v.t);
      } else {
        v.lam = active * mu0 / v.t;
      }
    }
  }

  // Fills residuals_ and info_'s norms; returns the average complementarity mu.
  double computeResiduals(const Qp& qp) {
    double stationarity = 0.0;
    double equality = 0.0;
    double inequality = 0.0;
    double complementarity = 0.0;
    double complementarity_sum = 0.0;
    for (std::size_t k = 0; k < stageCount(); ++k) {
      const Stage& s = qp.stages[k];
      const StageVariables& v = vars_[k];
      const StageBounds& bounds = bounds_[k];
      StageResiduals& res = residuals_[k];
      const bool terminal = isTerminal(k);

      res.stat_x = s.q;
      res.stat_x.noalias() += s.Q * v.x;
      if (k > 0) res.stat_x -= vars_[k - 1].pi;
      if (terminal) {
        res.stat_u.setZero();
        res.dynamics.setZero();
      } else {
        res.stat_x.noalias() += s.S.transpose() * v.u;
        res.stat_x.noalias() += s.A.transpose() * v.pi;
        res.stat_u = s.r;
        res.stat_u.noalias() += s.R * v.u;
        res.stat_u.noalias() += s.S * v.x;
        res.stat_u.noalias() += s.B.transpose() * v.pi;
        res.dynamics = s.b - vars_[k + 1].x;
        res.dynamics.noalias() += s.A * v.x;
        res.dynamics.noalias() += s.B * v.u;
      }
      const RowArray net_multiplier = v.lam.template segment<kRows>(Layout::kUpper) -
                                      v.lam.template segment<kRows>(Layout::kLower);
      ocp_qp_detail::addRowsTransposed(s, terminal, net_multiplier, res.stat_x, res.stat_u);

      const RowArray rows = ocp_qp_detail::evaluateRows(s, terminal, v.x, v.u);
      SideArray values;
      values.template segment<kRows>(Layout::kLower) = rows + v.sl - bounds.lower;
      values.template segment<kRows>(Layout::kUpper) = bounds.upper + v.su - rows;
      values.template segment<kRows>(Layout::kLowerSlack) = v.sl;
      values.template segment<kRows>(Layout::kUpperSlack) = v.su;
      res.sides = bounds.active * (values - v.t);

      const auto soft_l = bounds.active.template segment<kRows>(Layout::kLowerSlack);
      const auto soft_u = bounds.active.template segment<kRows>(Layout::kUpperSlack);
      res.stat_sl =
          soft_l * (bounds.Z * v.sl + bounds.z - v.lam.template segment<kRows>(Layout::kLower) -
                    v.lam.template segment<kRows>(Layout::kLowerSlack));
      res.stat_su =
          soft_u * (bounds.Z * v.su + bounds.z - v.lam.template segment<kRows>(Layout::kUpper) -
                    v.lam.template segment<kRows>(Layout::kUpperSlack));

      // x_0 is data, so its stationarity is no optimality condition.
      if (k > 0)
        stationarity = std::max(stationarity, res.stat_x.template lpNorm<Eigen::Infinity>());
      stationarity = std::max(stationarity, res.stat_u.template lpNorm<Eigen::Infinity>());
      stationarity = std::max(stationarity, res.stat_sl.abs().maxCoeff());
      stationarity = std::max(stationarity, res.stat_su.abs().maxCoeff());
      equality = std::max(equality, res.dynamics.template lpNorm<Eigen::Infinity>());
      inequality = std::max(inequality, res.sides.abs().maxCoeff());
      const SideArray products = bounds.active * v.lam * v.t;
      complementarity = std::max(complementarity, products.maxCoeff());
      complementarity_sum += products.sum();
    }
    info_.stationarity = stationarity;
    info_.equality = equality;
    info_.inequality = inequality;
    info_.complementarity = complementarity;
    return active_sides_ > 0 ? complementarity_sum / active_sides_ : 0.0;
  }

  bool isConverged() const {
    return info_.stationarity <= settings_.tol_stationarity &&
           info_.equality <= settings_.tol_equality &&
           info_.inequality <= settings_.tol_inequality &&
           info_.complementarity <= settings_.tol_complementarity;
  }

  // One Mehrotra predictor-corrector iteration. False on a numerical failure.
  bool takeStep(const Qp& qp, double mu) {
    const StageDynamics dynamics{qp};
    buildNewtonMatrices(qp);
    if (!riccati_.factorize(systems_, dynamics, settings_.regularization)) return false;

    if (active_sides_ == 0) {
      // Without inequalities the QP is one linear system: the full Newton step solves it.
      for (std::size_t k = 0; k < stageCount(); ++k) complementarity_rhs_[k].setZero();
      computeStep(qp, dynamics, step_);
      applyStep({1.0, 1.0});
      return true;
    }

    // Predictor: the pure Newton (affine-scaling) direction towards lam * t = 0.
    for (std::size_t k = 0; k < stageCount(); ++k) {
      complementarity_rhs_[k] = bounds_[k].active * vars_[k].lam * vars_[k].t;
    }
    computeStep(qp, dynamics, affine_);
    const StepLengths affine = maxStep(affine_);
    double mu_affine = 0.0;
    for (std::size_t k = 0; k < stageCount(); ++k) {
      const StageVariables& v = vars_[k];
      const StageVariables& d = affine_[k];
      mu_affine +=
          (bounds_[k].active * (v.lam + affine.dual * d.lam) * (v.t + affine.primal * d.t)).sum();
    }
    mu_affine /= active_sides_;
    const double sigma = std::clamp(std::pow(mu_affine / mu, 3.0), 0.0, 1.0);
    // Never aim far below the complementarity tolerance: pushing lam / t further only
    // ill-conditions the Riccati recursion and stalls stationarity.
    const double target = std::max(sigma * mu, 0.1 * settings_.tol_complementarity);

    // Corrector: centred towards max(sigma mu, floor), with the predictor's second-order term.
    for (std::size_t k = 0; k < stageCount(); ++k) {
      complementarity_rhs_[k] =
          bounds_[k].active * (vars_[k].lam * vars_[k].t + affine_[k].lam * affine_[k].t - target);
    }
    computeStep(qp, dynamics, step_);
    const StepLengths to_boundary = maxStep(step_);
    const StepLengths alpha{std::min(1.0, settings_.step_fraction * to_boundary.primal),
                            std::min(1.0, settings_.step_fraction * to_boundary.dual)};
    const double shorter = std::min(alpha.primal, alpha.dual);
    if (!std::isfinite(shorter) || shorter < settings_.min_step) return false;
    applyStep(alpha);
    return true;
  }

  // Stage Hessians with the inequalities folded in: a side with multiplier lam and slack t adds
  // the weight lam / t; a soft row's slack is eliminated too, which lowers the weight to
  // w (Z + w_slack) / (Z + w + w_slack): a soft row can never stiffen the system beyond Z.
  void buildNewtonMatrices(const Qp& qp) {
    for (std::size_t k = 0; k < stageCount(); ++k) {
      const Stage& s = qp.stages[k];
      const StageBounds& bounds = bounds_[k];
      StageElimination& e = eliminations_[k];
      e.inv_t = bounds.active / vars_[k].t;
      e.w = vars_[k].lam * e.inv_t;
      const auto w_l = e.w.template segment<kRows>(Layout::kLower);
      const auto w_u = e.w.template segment<kRows>(Layout::kUpper);
      const auto soft_l = bounds.active.template segment<kRows>(Layout::kLowerSlack);
      const auto soft_u = bounds.active.template segment<kRows>(Layout::kUpperSlack);
      e.gain_l = soft_l / (bounds.Z + w_l + e.w.template segment<kRows>(Layout::kLowerSlack) +
                           (1.0 - soft_l));
      e.gain_u = soft_u / (bounds.Z + w_u + e.w.template segment<kRows>(Layout::kUpperSlack) +
                           (1.0 - soft_u));
      e.row_weight = w_l - w_l * w_l * e.gain_l + w_u - w_u * w_u * e.gain_u;

      typename Riccati::StageSystem& sys = systems_[k];
      sys.Q = s.Q;
      if (isTerminal(k)) {
        sys.S.setZero();
        sys.R.setZero();
      } else {
        sys.S = s.S;
        sys.R = s.R;
      }
      ocp_qp_detail::addRowsGram(s, isTerminal(k), e.row_weight, sys.Q, sys.S, sys.R);
    }
  }

  // Newton direction for the current complementarity right-hand side (lam t - target).
  void computeStep(const Qp& qp, const StageDynamics& dynamics, std::vector<StageVariables>& out) {
    for (std::size_t k = 0; k < stageCount(); ++k) {
      const Stage& s = qp.stages[k];
      const StageBounds& bounds = bounds_[k];
      const StageVariables& v = vars_[k];
      const StageResiduals& res = residuals_[k];
      StageElimination& e = eliminations_[k];
      const SideArray rho = (complementarity_rhs_[k] + v.lam * res.sides) * e.inv_t;
      const auto soft_l = bounds.active.template segment<kRows>(Layout::kLowerSlack);
      const auto soft_u = bounds.active.template segment<kRows>(Layout::kUpperSlack);
      const auto rho_l = rho.template segment<kRows>(Layout::kLower);
      const auto rho_u = rho.template segment<kRows>(Layout::kUpper);
      const auto w_l = e.w.template segment<kRows>(Layout::kLower);
      const auto w_u = e.w.template segment<kRows>(Layout::kUpper);
      e.rhs_sl = soft_l * (res.stat_sl + rho_l + rho.template segment<kRows>(Layout::kLowerSlack));
      e.rhs_su = soft_u * (res.stat_su + rho_u + rho.template segment<kRows>(Layout::kUpperSlack));
      const RowArray row_gradient =
          rho_l - w_l * e.rhs_sl * e.gain_l - rho_u + w_u * e.rhs_su * e.gain_u;
      typename Riccati::StageSystem& sys = systems_[k];
      sys.gx = res.stat_x;
      sys.gu = res.stat_u;
      ocp_qp_detail::addRowsTransposed(s, isTerminal(k), row_gradient, sys.gx, sys.gu);
      sys.e = res.dynamics;
    }
    riccati_.solve(systems_, dynamics, newton_);

    for (std::size_t k = 0; k < stageCount(); ++k) {
      const StageBounds& bounds = bounds_[k];
      const StageVariables& v = vars_[k];
      const StageResiduals& res = residuals_[k];
      const StageElimination& e = eliminations_[k];
      StageVariables& d = out[k];
      d.x = newton_[k].dx;
      d.u = newton_[k].du;
      d.pi = newton_[k].dpi;
      // Rows are linear, so the row change is the rows evaluated at the step.
      const RowArray drows = ocp_qp_detail::evaluateRows(qp.stages[k], isTerminal(k), d.x, d.u);
      const auto w_l = e.w.template segment<kRows>(Layout::kLower);
      const auto w_u = e.w.template segment<kRows>(Layout::kUpper);
      d.sl = -(e.rhs_sl + w_l * drows) * e.gain_l;
      d.su = (w_u * drows - e.rhs_su) * e.gain_u;
      SideArray value_change;
      value_change.template segment<kRows>(Layout::kLower) = drows + d.sl;
      value_change.template segment<kRows>(Layout::kUpper) = d.su - drows;
      value_change.template segment<kRows>(Layout::kLowerSlack) = d.sl;
      value_change.template segment<kRows>(Layout::kUpperSlack) = d.su;
      d.t = bounds.active * (res.sides + value_change);
      d.lam = -(complementarity_rhs_[k] + v.lam * d.t) * e.inv_t;
    }
  }

  struct StepLengths {
    double primal;  // x, u, the slacks t and the soft slacks
    double dual;    // pi and lam
  };

  // Largest alphas in (0, 1] keeping t + primal dt >= 0 and lam + dual dlam >= 0; without
  // split_step both are the smaller of the two.
  StepLengths maxStep(const std::vector<StageVariables>& step) const {
    // alpha = 1 / max(1, max_i -d_i / v_i) (t and lam are > 0 on every side: inactive sides
    // hold t = 1, lam = 0 and a zero step). Branch-free, so it vectorizes; the branchy min over
    // only the decreasing components was 10% of a solve in mispredictions.
    double shrink_primal = 1.0;
    double shrink_dual = 1.0;
    for (std::size_t k = 0; k < stageCount(); ++k) {
      const StageVariables& v = vars_[k];
      const StageVariables& d = step[k];
      const SideArray& active = bounds_[k].active;
      shrink_primal = std::max(shrink_primal, (-d.t / v.t).maxCoeff());
      shrink_dual =
          std::max(shrink_dual, (-(active * d.lam) / (v.lam + (1.0 - active))).maxCoeff());
    }
    if (!settings_.split_step) shrink_primal = shrink_dual = std::max(shrink_primal, shrink_dual);
    return {1.0 / shrink_primal, 1.0 / shrink_dual};
  }

  void applyStep(const StepLengths& alpha) {
    for (std::size_t k = 0; k < stageCount(); ++k) {
      StageVariables& v = vars_[k];
      const StageVariables& d = step_[k];
      if (k > 0) v.x += alpha.primal * d.x;
      v.u += alpha.primal * d.u;
      v.t += alpha.primal * d.t;
      v.sl += alpha.primal * d.sl;
      v.su += alpha.primal * d.su;
      v.pi += alpha.dual * d.pi;
      v.lam += alpha.dual * d.lam;
    }
  }

  double objective(const Qp& qp) const {
    double value = 0.0;
    for (std::size_t k = 0; k < stageCount(); ++k) {
      const Stage& s = qp.stages[k];
      const StageVariables& v = vars_[k];
      value += 0.5 * v.x.dot(s.Q * v.x) + s.q.dot(v.x);
      if (!isTerminal(k)) {
        value += v.u.dot(s.S * v.x) + 0.5 * v.u.dot(s.R * v.u) + s.r.dot(v.u);
      }
      const RowArray& z = bounds_[k].z;
      const RowArray& Z = bounds_[k].Z;
      value += (z * (v.sl + v.su) + 0.5 * Z * (v.sl * v.sl + v.su * v.su)).sum();
    }
    return value;
  }

  void storeSolution() {
    for (std::size_t k = 0; k < stageCount(); ++k) {
      const StageVariables& v = vars_[k];
      auto& out = solution_.stages[k];
      out.x = v.x;
      out.u = v.u;
      out.pi = v.pi;
      out.lam_lbu = v.lam.template segment<NU>(Layout::kLower + Layout::kInput).matrix();
      out.lam_ubu = v.lam.template segment<NU>(Layout::kUpper + Layout::kInput).matrix();
      out.lam_lbx = v.lam.template segment<NBX>(Layout::kLower + Layout::kState).matrix();
      out.lam_ubx = v.lam.template segment<NBX>(Layout::kUpper + Layout::kState).matrix();
      out.lam_lg = v.lam.template segment<NG>(Layout::kLower + Layout::kGeneral).matrix();
      out.lam_ug = v.lam.template segment<NG>(Layout::kUpper + Layout::kGeneral).matrix();
      out.slack_lbx = v.sl.template segment<NBX>(Layout::kState).matrix();
      out.slack_ubx = v.su.template segment<NBX>(Layout::kState).matrix();
      out.slack_lg = v.sl.template segment<NG>(Layout::kGeneral).matrix();
      out.slack_ug = v.su.template segment<NG>(Layout::kGeneral).matrix();
    }
    has_solution_ = true;
  }

  int horizon_;
  OcpQpSettings settings_;
  OcpQpInfo info_;
  Solution solution_;
  bool has_solution_ = false;
  int active_sides_ = 0;

  std::vector<StageBounds> bounds_;
  std::vector<StageVariables> vars_;
  std::vector<StageVariables> step_;
  std::vector<StageVariables> affine_;
  std::vector<StageResiduals> residuals_;
  std::vector<StageElimination> eliminations_;
  std::vector<typename Riccati::StageSystem> systems_;
  std::vector<typename Riccati::StageStep> newton_;
  std::vector<SideArray> complementarity_rhs_;
  Riccati riccati_;
};

template <int NX, int NU, int NG, int NBX>
const OcpQpInfo& OcpQpSolver<NX, NU, NG, NBX>::solve(const Qp& qp) {
  info_ = OcpQpInfo{};
  if (!isValid(qp)) {
    info_.status = OcpQpStatus::InvalidProblem;
    return info_;
  }
  prepareBounds(qp);
  initialize(qp, settings_.warm_start && has_solution_);
  info_.status = OcpQpStatus::MaxIterations;
  for (int iteration = 0;; ++iteration) {
    const double mu = computeResiduals(qp);
    if (!std::isfinite(mu) || !std::isfinite(info_.stationarity) ||
        !std::isfinite(info_.equality) || !std::isfinite(info_.inequality)) {
      info_.status = OcpQpStatus::NumericalFailure;
      break;
    }
    if (isConverged()) {
      info_.status = OcpQpStatus::Solved;
      break;
    }
    if (iteration >= settings_.max_iterations) break;
    if (!takeStep(qp, mu)) {
      info_.status = OcpQpStatus::NumericalFailure;
      break;
    }
    info_.iterations = iteration + 1;
  }
  info_.objective = objective(qp);
  storeSolution();
  return info_;
}

}  // namespace pitwall
