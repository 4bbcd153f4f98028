#pragma once

#include <random>

#include <Eigen/Core>

#include "solver/qp/ocp_qp.hpp"

namespace pitwall::ocp_qp_test {

template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> randomMatrix(std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> normal(0.0, scale);
  return Eigen::Matrix<double, Rows, Cols>::NullaryExpr([&]() { return normal(rng); });
}

// A random strictly convex LQ problem: each stage's joint Hessian [Q S'; S R] is M M' / n + 0.1 I,
// the dynamics are near the identity (mildly unstable or stable), no inequalities.
template <int NX, int NU, int NG>
OcpQp<NX, NU, NG> makeRandomLqQp(int horizon, std::mt19937& rng) {
  constexpr int kN = NX + NU;
  OcpQp<NX, NU, NG> qp(horizon);
  qp.x0 = randomMatrix<NX, 1>(rng);
  for (int k = 0; k <= horizon; ++k) {
    auto& s = qp.stages[static_cast<std::size_t>(k)];
    const Eigen::Matrix<double, kN, kN> M = randomMatrix<kN, kN>(rng);
    const Eigen::Matrix<double, kN, kN> H =
        M * M.transpose() / kN + 0.1 * Eigen::Matrix<double, kN, kN>::Identity();
    s.Q = H.template topLeftCorner<NX, NX>();
    s.q = randomMatrix<NX, 1>(rng);
    if (k == horizon) break;
    s.S = H.template bottomLeftCorner<NU, NX>();
    s.R = H.template bottomRightCorner<NU, NU>();
    s.r = randomMatrix<NU, 1>(rng);
    s.A = Eigen::Matrix<double, NX, NX>::Identity() + randomMatrix<NX, NX>(rng, 0.1);
    s.B = randomMatrix<NX, NU>(rng, 0.5);
    s.b = randomMatrix<NX, 1>(rng, 0.1);
  }
  return qp;
}

// Input boxes, `nbx` state-box rows and `ng` random general rows per stage, all placed within
// +-margin of one feasible trajectory (small random inputs pushed through the dynamics): the hard
// problem is feasible, while the LQ optimum (pulled away by the random gradients) violates many.
// Stage 0 gets no state rows because x_0 is data.
template <int NX, int NU, int NG>
void addFeasibleConstraints(OcpQp<NX, NU, NG>& qp, int nbx, int ng, double margin,
                            std::mt19937& rng) {
  const int n = qp.horizon();
  Eigen::Matrix<double, NX, 1> x = qp.x0;
  for (int k = 0; k <= n; ++k) {
    auto& s = qp.stages[static_cast<std::size_t>(k)];
    const Eigen::Matrix<double, NU, 1> u =
        k < n ? randomMatrix<NU, 1>(rng, 0.3) : Eigen::Matrix<double, NU, 1>::Zero();
    if (k < n) {
      s.lbu = u.array() - margin;
      s.ubu = u.array() + margin;
    }
    if (k > 0) {
      s.nbx = nbx;
      for (int i = 0; i < nbx; ++i) {
        const int j = (i * 3 + k) % NX;
        s.idxbx[static_cast<std::size_t>(i)] = j;
        s.lbx(i) = x(j) - margin;
        s.ubx(i) = x(j) + margin;
      }
    }
    s.ng = ng;
    s.C.setZero();
    s.D.setZero();
    for (int i = 0; i < ng; ++i) {
      s.C.row(i) = randomMatrix<1, NX>(rng);
      if (k < n) s.D.row(i) = randomMatrix<1, NU>(rng);
      const double value = s.C.row(i).dot(x) + (k < n ? s.D.row(i).dot(u) : 0.0);
      s.lg(i) = value - margin;
      s.ug(i) = value + margin;
    }
    if (k < n) x = s.A * x + s.B * u + s.b;
  }
}

}  // namespace pitwall::ocp_qp_test
