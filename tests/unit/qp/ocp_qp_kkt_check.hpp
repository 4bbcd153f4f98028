#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "solver/qp/ocp_qp.hpp"
#include "solver/qp/ocp_qp_solution.hpp"

namespace pitwall::ocp_qp_test {

// Worst violation of each first-order optimality condition, computed straight from the problem
// data (independently of the solver's internal row layout). For a convex QP all four near zero
// certify the solution optimal.
struct KktViolation {
  double stationarity = 0.0;
  double primal = 0.0;           // dynamics, x_0, bounds (soft: bound relaxed by its slack)
  double dual = 0.0;             // negative multipliers, incl. the soft slacks' implied ones
  double complementarity = 0.0;  // |multiplier * distance to its bound|
  double worst() const { return std::max({stationarity, primal, dual, complementarity}); }
};

namespace kkt_detail {

// One one-sided row value >= bound, with multiplier lam; soft rows add slack and pay z, Z.
inline void checkSide(double value, double bound, double lam, bool soft, double slack, double z,
                      double Z, KktViolation& v) {
  if (!std::isfinite(bound)) {
    v.dual = std::max(v.dual, std::abs(lam));
    return;
  }
  const double s = soft ? slack : 0.0;
  const double distance = value + s - bound;
  v.primal = std::max(v.primal, -distance);
  v.dual = std::max(v.dual, -lam);
  v.complementarity = std::max(v.complementarity, std::abs(lam * distance));
  if (soft) {
    // d/ds [z s + Z s^2 / 2 - lam s] = nu >= 0 with nu s = 0.
    const double nu = z + Z * s - lam;
    v.primal = std::max(v.primal, -s);
    v.dual = std::max(v.dual, -nu);
    v.complementarity = std::max(v.complementarity, std::abs(nu * s));
  }
}

}  // namespace kkt_detail

template <int NX, int NU, int NG>
KktViolation kktViolation(const OcpQp<NX, NU, NG>& qp, const OcpQpSolution<NX, NU, NG>& sol) {
  KktViolation v;
  const int n = qp.horizon();
  v.primal = (sol.stages[0].x - qp.x0).template lpNorm<Eigen::Infinity>();
  for (int k = 0; k <= n; ++k) {
    const auto& s = qp.stages[static_cast<std::size_t>(k)];
    const auto& y = sol.stages[static_cast<std::size_t>(k)];
    const bool terminal = k == n;
    Eigen::Matrix<double, NX, 1> gx = s.Q * y.x + s.q;
    Eigen::Matrix<double, NU, 1> gu = Eigen::Matrix<double, NU, 1>::Zero();
    if (k > 0) gx -= sol.stages[static_cast<std::size_t>(k - 1)].pi;
    if (!terminal) {
      gx += s.S.transpose() * y.u + s.A.transpose() * y.pi;
      gu = s.R * y.u + s.S * y.x + s.r + s.B.transpose() * y.pi;
      const auto& next = sol.stages[static_cast<std::size_t>(k + 1)];
      v.primal = std::max(
          v.primal, (s.A * y.x + s.B * y.u + s.b - next.x).template lpNorm<Eigen::Infinity>());
      for (int i = 0; i < NU; ++i) {
        gu(i) -= y.lam_lbu(i) - y.lam_ubu(i);
        kkt_detail::checkSide(y.u(i), s.lbu(i), y.lam_lbu(i), false, 0.0, 0.0, 0.0, v);
        kkt_detail::checkSide(-y.u(i), -s.ubu(i), y.lam_ubu(i), false, 0.0, 0.0, 0.0, v);
      }
    }
    for (int i = 0; i < s.nbx; ++i) {
      const int j = s.idxbx[static_cast<std::size_t>(i)];
      const bool soft = s.soft_bx[static_cast<std::size_t>(i)];
      gx(j) -= y.lam_lbx(i) - y.lam_ubx(i);
      kkt_detail::checkSide(y.x(j), s.lbx(i), y.lam_lbx(i), soft, y.slack_lbx(i), s.z_bx(i),
                            s.Z_bx(i), v);
      kkt_detail::checkSide(-y.x(j), -s.ubx(i), y.lam_ubx(i), soft, y.slack_ubx(i), s.z_bx(i),
                            s.Z_bx(i), v);
    }
    for (int i = 0; i < s.ng; ++i) {
      double row = s.C.row(i).dot(y.x);
      if (!terminal) row += s.D.row(i).dot(y.u);
      const bool soft = s.soft_g[static_cast<std::size_t>(i)];
      const double net = y.lam_lg(i) - y.lam_ug(i);
      gx -= net * s.C.row(i).transpose();
      if (!terminal) gu -= net * s.D.row(i).transpose();
      kkt_detail::checkSide(row, s.lg(i), y.lam_lg(i), soft, y.slack_lg(i), s.z_g(i), s.Z_g(i), v);
      kkt_detail::checkSide(-row, -s.ug(i), y.lam_ug(i), soft, y.slack_ug(i), s.z_g(i), s.Z_g(i),
                            v);
    }
    if (k > 0) v.stationarity = std::max(v.stationarity, gx.template lpNorm<Eigen::Infinity>());
    v.stationarity = std::max(v.stationarity, gu.template lpNorm<Eigen::Infinity>());
  }
  return v;
}

}  // namespace pitwall::ocp_qp_test
