#pragma once

#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace pitwall::ocp_qp_detail {

// The interior-point Newton system of an OCP-QP, after the inequalities have been folded into
// the stage Hessians and gradients, is the KKT system of an equality-constrained LQ problem:
//   min sum 1/2 [dx;du]'[Q S';S R][dx;du] + gx'dx + gu'du   s.t. dx_{k+1} = A dx + B du + e_k,
// with dx_0 = 0 because x_0 is fixed. The Riccati recursion solves it stage by stage in
// O(N (nx + nu)^3). factorize() does the matrix part once per iteration; solve() is the vector
// part, run twice per iteration (predictor and corrector) on the same factorization.
template <int NX, int NU>
class RiccatiRecursion {
 public:
  using MatrixXX = Eigen::Matrix<double, NX, NX>;
  using MatrixUX = Eigen::Matrix<double, NU, NX>;
  using MatrixXU = Eigen::Matrix<double, NX, NU>;
  using MatrixUU = Eigen::Matrix<double, NU, NU>;
  using VectorX = Eigen::Matrix<double, NX, 1>;
  using VectorU = Eigen::Matrix<double, NU, 1>;

  // Per-stage input of the recursion, filled by the caller before factorize()/solve().
  struct StageSystem {
    MatrixXX Q = MatrixXX::Zero();
    MatrixUX S = MatrixUX::Zero();
    MatrixUU R = MatrixUU::Zero();
    VectorX gx = VectorX::Zero();
    VectorU gu = VectorU::Zero();
    VectorX e = VectorX::Zero();  // dynamics residual A x + B u + b - x_{k+1}
  };

  // Per-stage output: the Newton direction.
  struct StageStep {
    VectorX dx = VectorX::Zero();
    VectorU du = VectorU::Zero();
    VectorX dpi = VectorX::Zero();
  };

  explicit RiccatiRecursion(int horizon)
      : horizon_(horizon), factors_(static_cast<std::size_t>(horizon + 1)) {}

  // A, B come from stage k's dynamics; systems has N + 1 entries (the terminal uses Q, gx only).
  // Returns false if a stage Hessian R + B'PB is not positive definite.
  template <typename DynamicsAt>
  bool factorize(const std::vector<StageSystem>& systems, const DynamicsAt& dynamics,
                 double regularization) {
    Factor& terminal = factors_[static_cast<std::size_t>(horizon_)];
    terminal.P = systems[static_cast<std::size_t>(horizon_)].Q;
    terminal.P.diagonal().array() += regularization;
    for (int k = horizon_ - 1; k >= 0; --k) {
      const auto ks = static_cast<std::size_t>(k);
      const StageSystem& sys = systems[ks];
      const MatrixXX& A = dynamics.A(k);
      const MatrixXU& B = dynamics.B(k);
      const MatrixXX& P_next = factors_[ks + 1].P;
      Factor& f = factors_[ks];
      // lazyProduct: at these sizes Eigen's blocked GEMM path costs more than it saves.
      const MatrixXX PA = P_next.lazyProduct(A);
      const MatrixXU PB = P_next.lazyProduct(B);
      MatrixUU H = sys.R;
      H.noalias() += B.transpose().lazyProduct(PB);
      H.diagonal().array() += regularization;
      MatrixUX G = sys.S;
      G.noalias() += B.transpose().lazyProduct(PA);
      f.H_llt.compute(H);
      if (f.H_llt.info() != Eigen::Success) return false;
      f.K = -G;
      choleskySolveInPlace(f.H_llt.matrixLLT(), f.K);
      if (k > 0) {
        // P_k = sym(Q) + A'PA - G'H^{-1}G, built from its lower triangle and mirrored: exactly
        // symmetric, so rounding never drifts it indefinite, at 28 of the 49 dot products.
        for (int j = 0; j < NX; ++j) {
          for (int i = j; i < NX; ++i) {
            const double value = 0.5 * (sys.Q(i, j) + sys.Q(j, i)) + A.col(i).dot(PA.col(j)) +
                                 G.col(i).dot(f.K.col(j));
            f.P(i, j) = value;
            f.P(j, i) = value;
          }
        }
        f.P.diagonal().array() += regularization;
      }
    }
    return true;
  }

  template <typename DynamicsAt>
  void solve(const std::vector<StageSystem>& systems, const DynamicsAt& dynamics,
             std::vector<StageStep>& steps) {
    Factor& terminal = factors_[static_cast<std::size_t>(horizon_)];
    terminal.p = systems[static_cast<std::size_t>(horizon_)].gx;
    for (int k = horizon_ - 1; k >= 0; --k) {
      const auto ks = static_cast<std::size_t>(k);
      const StageSystem& sys = systems[ks];
      const Factor& next = factors_[ks + 1];
      Factor& f = factors_[ks];
      // v is the cost-to-go gradient seen through the dynamics offset.
      VectorX v = next.p;
      v.noalias() += next.P * sys.e;
      VectorU g = sys.gu;
      g.noalias() += dynamics.B(k).transpose() * v;
      f.kff = -g;
      choleskySolveInPlace(f.H_llt.matrixLLT(), f.kff);
      if (k > 0) {
        f.p = sys.gx;
        f.p.noalias() += dynamics.A(k).transpose() * v;
        f.p.noalias() += f.K.transpose() * g;
      }
    }
    steps[0].dx.setZero();
    for (int k = 0; k < horizon_; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      StageStep& step = steps[ks];
      StageStep& next = steps[ks + 1];
      const Factor& f = factors_[ks];
      step.du = f.kff;
      step.du.noalias() += f.K * step.dx;
      next.dx = systems[ks].e;
      next.dx.noalias() += dynamics.A(k) * step.dx;
      next.dx.noalias() += dynamics.B(k) * step.du;
      step.dpi = factors_[ks + 1].p;
      step.dpi.noalias() += factors_[ks + 1].P * next.dx;
    }
    steps[static_cast<std::size_t>(horizon_)].du.setZero();
    steps[static_cast<std::size_t>(horizon_)].dpi.setZero();
  }

 private:
  // X <- (L L')^{-1} X with L the lower triangle of llt. Plain substitution: Eigen's triangular
  // solve takes its general (blocked) path for a matrix right-hand side, slow at these sizes.
  template <int Cols>
  static void choleskySolveInPlace(const MatrixUU& llt, Eigen::Matrix<double, NU, Cols>& X) {
    for (int i = 0; i < NU; ++i) {
      for (int j = 0; j < i; ++j) X.row(i) -= llt(i, j) * X.row(j);
      X.row(i) /= llt(i, i);
    }
    for (int i = NU - 1; i >= 0; --i) {
      for (int j = i + 1; j < NU; ++j) X.row(i) -= llt(j, i) * X.row(j);
      X.row(i) /= llt(i, i);
    }
  }

  struct Factor {
    MatrixXX P = MatrixXX::Zero();  // cost-to-go Hessian at this stage
    VectorX p = VectorX::Zero();    // cost-to-go gradient
    MatrixUX K = MatrixUX::Zero();  // feedback gain du = K dx + kff
    VectorU kff = VectorU::Zero();
    Eigen::LLT<MatrixUU> H_llt;
  };

  int horizon_;
  std::vector<Factor> factors_;
};

}  // namespace pitwall::ocp_qp_detail
