#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "solver/qp/ocp_qp.hpp"

namespace pitwall::ocp_qp_test {

// The same OCP-QP written as one dense QP in y = [x_0 .. x_N, u_0 .. u_{N-1}], solved by plain
// dense linear algebra: the independent reference for the structured solver.
template <int NX, int NU, int NG>
class DenseOcpQp {
 public:
  explicit DenseOcpQp(const OcpQp<NX, NU, NG>& qp)
      : n_(qp.horizon()), size_((n_ + 1) * NX + n_ * NU) {
    H_ = Eigen::MatrixXd::Zero(size_, size_);
    g_ = Eigen::VectorXd::Zero(size_);
    A_eq_ = Eigen::MatrixXd::Zero((n_ + 1) * NX, size_);
    b_eq_ = Eigen::VectorXd::Zero((n_ + 1) * NX);
    A_eq_.block(0, 0, NX, NX).setIdentity();
    b_eq_.head(NX) = qp.x0;
    for (int k = 0; k <= n_; ++k) {
      const auto& s = qp.stages[static_cast<std::size_t>(k)];
      H_.block(x(k), x(k), NX, NX) = s.Q;
      g_.segment(x(k), NX) = s.q;
      if (k == n_) break;
      H_.block(u(k), u(k), NU, NU) = s.R;
      H_.block(u(k), x(k), NU, NX) = s.S;
      H_.block(x(k), u(k), NX, NU) = s.S.transpose();
      g_.segment(u(k), NU) = s.r;
      // x_{k+1} - A x_k - B u_k = b_k
      const int row = (k + 1) * NX;
      A_eq_.block(row, x(k + 1), NX, NX).setIdentity();
      A_eq_.block(row, x(k), NX, NX) = -s.A;
      A_eq_.block(row, u(k), NX, NU) = -s.B;
      b_eq_.segment(row, NX) = s.b;
    }
    // Dynamics as an affine map of the inputs: y = T w + t0 with w = [u_0 .. u_{N-1}].
    T_ = Eigen::MatrixXd::Zero(size_, n_ * NU);
    t0_ = Eigen::VectorXd::Zero(size_);
    t0_.head(NX) = qp.x0;
    for (int k = 0; k < n_; ++k) {
      const auto& s = qp.stages[static_cast<std::size_t>(k)];
      T_.block(x(k + 1), 0, NX, n_ * NU) = s.A * T_.block(x(k), 0, NX, n_ * NU);
      T_.block(x(k + 1), k * NU, NX, NU) += s.B;
      t0_.segment(x(k + 1), NX) = s.A * t0_.segment(x(k), NX) + s.b;
      T_.block(u(k), k * NU, NU, NU).setIdentity();
    }
  }

  int x(int k) const { return k * NX; }
  int u(int k) const { return (n_ + 1) * NX + k * NU; }

  // Equality-constrained minimizer from the full KKT matrix [H A'; A 0] (symmetric indefinite).
  Eigen::VectorXd solveWithoutInequalities() const {
    const int m = static_cast<int>(A_eq_.rows());
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(size_ + m, size_ + m);
    kkt.topLeftCorner(size_, size_) = H_;
    kkt.topRightCorner(size_, m) = A_eq_.transpose();
    kkt.bottomLeftCorner(m, size_) = A_eq_;
    Eigen::VectorXd rhs(size_ + m);
    rhs << -g_, b_eq_;
    const Eigen::VectorXd solution = kkt.ldlt().solve(rhs);
    return solution.head(size_);
  }

  // Minimizer with input boxes only: the condensed strictly convex QP in w by projected
  // Gauss-Seidel (coordinate descent with clamping), which converges to the unique minimizer.
  Eigen::VectorXd solveWithInputBoxes(const Eigen::VectorXd& lower,
                                      const Eigen::VectorXd& upper) const {
    const Eigen::MatrixXd Hc = T_.transpose() * H_ * T_;
    const Eigen::VectorXd gc = T_.transpose() * (H_ * t0_ + g_);
    Eigen::VectorXd w = Eigen::VectorXd::Zero(n_ * NU);
    for (int sweep = 0; sweep < 200000; ++sweep) {
      double change = 0.0;
      for (int i = 0; i < w.size(); ++i) {
        const double gradient = Hc.row(i).dot(w) + gc(i);
        const double updated = std::clamp(w(i) - gradient / Hc(i, i), lower(i), upper(i));
        change = std::max(change, std::abs(updated - w(i)));
        w(i) = updated;
      }
      if (change < 1e-14) break;
    }
    return T_ * w + t0_;
  }

  double objective(const Eigen::VectorXd& y) const { return 0.5 * y.dot(H_ * y) + g_.dot(y); }

 private:
  int n_;
  int size_;
  Eigen::MatrixXd H_;
  Eigen::VectorXd g_;
  Eigen::MatrixXd A_eq_;
  Eigen::VectorXd b_eq_;
  Eigen::MatrixXd T_;
  Eigen::VectorXd t0_;
};

}  // namespace pitwall::ocp_qp_test
