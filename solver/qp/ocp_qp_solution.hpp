#pragma once

#include <vector>

#include <Eigen/Core>

namespace pitwall {

// Primal and dual solution of one stage. Multipliers are >= 0, one per side of each row:
// stationarity reads  grad f + A'pi_k - pi_{k-1} + B'pi_k - sum (lam_lower - lam_upper) grad row =
// 0. The soft slacks are the amounts by which a soft row's lower / upper bound is violated.
template <int NX, int NU, int NG, int NBX = NX>
struct OcpQpStageSolution {
  Eigen::Matrix<double, NX, 1> x = Eigen::Matrix<double, NX, 1>::Zero();
  Eigen::Matrix<double, NU, 1> u = Eigen::Matrix<double, NU, 1>::Zero();
  Eigen::Matrix<double, NX, 1> pi = Eigen::Matrix<double, NX, 1>::Zero();  // for x_{k+1} = ...

  Eigen::Matrix<double, NU, 1> lam_lbu = Eigen::Matrix<double, NU, 1>::Zero();
  Eigen::Matrix<double, NU, 1> lam_ubu = Eigen::Matrix<double, NU, 1>::Zero();
  Eigen::Matrix<double, NBX, 1> lam_lbx = Eigen::Matrix<double, NBX, 1>::Zero();
  Eigen::Matrix<double, NBX, 1> lam_ubx = Eigen::Matrix<double, NBX, 1>::Zero();
  Eigen::Matrix<double, NG, 1> lam_lg = Eigen::Matrix<double, NG, 1>::Zero();
  Eigen::Matrix<double, NG, 1> lam_ug = Eigen::Matrix<double, NG, 1>::Zero();

  Eigen::Matrix<double, NBX, 1> slack_lbx = Eigen::Matrix<double, NBX, 1>::Zero();
  Eigen::Matrix<double, NBX, 1> slack_ubx = Eigen::Matrix<double, NBX, 1>::Zero();
  Eigen::Matrix<double, NG, 1> slack_lg = Eigen::Matrix<double, NG, 1>::Zero();
  Eigen::Matrix<double, NG, 1> slack_ug = Eigen::Matrix<double, NG, 1>::Zero();
};

// Stages 0..N; u and pi of stage N are unused (zero).
template <int NX, int NU, int NG, int NBX = NX>
struct OcpQpSolution {
  std::vector<OcpQpStageSolution<NX, NU, NG, NBX>> stages;
};

}  // namespace pitwall
