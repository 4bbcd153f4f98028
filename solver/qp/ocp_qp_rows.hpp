#pragma once

#include <Eigen/Core>

#include "solver/qp/ocp_qp.hpp"

namespace pitwall::ocp_qp_detail {

// Every inequality of a stage is a "row", a linear function of (x, u) with lb <= row <= ub. Rows
// are laid out as [input box (NU) | state box (NBX, first nbx used) | general (NG, first ng used)]
// so every per-row interior-point quantity is a fixed-size array and a solve allocates nothing.
template <int NX, int NU, int NG, int NBX>
struct RowLayout {
  static constexpr int kInput = 0;
  static constexpr int kState = NU;
  static constexpr int kGeneral = NU + NBX;
  static constexpr int kRows = NU + NBX + NG;
  // Each row has four one-sided inequalities ("sides"), each with an interior-point slack t >= 0
  // and a multiplier lam >= 0, stored blockwise:
  //   [row + sl - lb >= 0 | ub + su - row >= 0 | sl >= 0 | su >= 0].
  // Sides that do not exist (infinite bound, hard row) are masked out.
  static constexpr int kLower = 0;
  static constexpr int kUpper = kRows;
  static constexpr int kLowerSlack = 2 * kRows;
  static constexpr int kUpperSlack = 3 * kRows;
  static constexpr int kSides = 4 * kRows;
  using RowArray = Eigen::Array<double, kRows, 1>;
  using SideArray = Eigen::Array<double, kSides, 1>;
};

// Row values at (x, u).
template <int NX, int NU, int NG, int NBX>
typename RowLayout<NX, NU, NG, NBX>::RowArray evaluateRows(const OcpQpStage<NX, NU, NG, NBX>& stage,
                                                           bool terminal,
                                                           const Eigen::Matrix<double, NX, 1>& x,
                                                           const Eigen::Matrix<double, NU, 1>& u) {
  using Layout = RowLayout<NX, NU, NG, NBX>;
  typename Layout::RowArray rows = Layout::RowArray::Zero();
  if (!terminal) rows.template segment<NU>(Layout::kInput) = u.array();
  for (int i = 0; i < stage.nbx; ++i) rows(Layout::kState + i) = x(stage.idxbx[i]);
  Eigen::Matrix<double, NG, 1> general = stage.C * x;
  if (!terminal) general.noalias() += stage.D * u;
  for (int i = stage.ng; i < NG; ++i) general(i) = 0.0;
  rows.template segment<NG>(Layout::kGeneral) = general.array();
  return rows;
}

// grad_x += (d rows / dx)' v,  grad_u += (d rows / du)' v.
template <int NX, int NU, int NG, int NBX>
void addRowsTransposed(const OcpQpStage<NX, NU, NG, NBX>& stage, bool terminal,
                       const typename RowLayout<NX, NU, NG, NBX>::RowArray& v,
                       Eigen::Matrix<double, NX, 1>& grad_x, Eigen::Matrix<double, NU, 1>& grad_u) {
  using Layout = RowLayout<NX, NU, NG, NBX>;
  for (int i = 0; i < stage.nbx; ++i) grad_x(stage.idxbx[i]) += v(Layout::kState + i);
  const Eigen::Matrix<double, NG, 1> general = v.template segment<NG>(Layout::kGeneral).matrix();
  grad_x.noalias() += stage.C.transpose() * general;
  if (!terminal) {
    grad_u += v.template segment<NU>(Layout::kInput).matrix();
    grad_u.noalias() += stage.D.transpose() * general;
  }
}

// Hessian blocks += (d rows / d(x, u))' diag(w) (d rows / d(x, u)).
template <int NX, int NU, int NG, int NBX>
void addRowsGram(const OcpQpStage<NX, NU, NG, NBX>& stage, bool terminal,
                 const typename RowLayout<NX, NU, NG, NBX>::RowArray& w,
                 Eigen::Matrix<double, NX, NX>& Q, Eigen::Matrix<double, NU, NX>& S,
                 Eigen::Matrix<double, NU, NU>& R) {
  using Layout = RowLayout<NX, NU, NG, NBX>;
  for (int i = 0; i < stage.nbx; ++i) {
    Q(stage.idxbx[i], stage.idxbx[i]) += w(Layout::kState + i);
  }
  const Eigen::Matrix<double, NG, NX> weighted_C =
      w.template segment<NG>(Layout::kGeneral).matrix().asDiagonal() * stage.C;
  // C' diag(w) C is symmetric: its lower triangle, mirrored, is 28 of the 49 dot products.
  for (int j = 0; j < NX; ++j) {
    for (int i = j; i < NX; ++i) {
      const double value = stage.C.col(i).dot(weighted_C.col(j));
      Q(i, j) += value;
      if (i != j) Q(j, i) += value;
    }
  }
  if (!terminal) {
    R.diagonal() += w.template segment<NU>(Layout::kInput).matrix();
    S.noalias() += stage.D.transpose().lazyProduct(weighted_C);
    const Eigen::Matrix<double, NG, NU> weighted_D =
        w.template segment<NG>(Layout::kGeneral).matrix().asDiagonal() * stage.D;
    R.noalias() += stage.D.transpose().lazyProduct(weighted_D);
  }
}

}  // namespace pitwall::ocp_qp_detail
