#pragma once

#include <array>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace pitwall {

// One stage k of the stage-wise optimal-control QP (HPIPM's OCP-QP form):
//   cost        1/2 x'Qx + x'S'u + 1/2 u'Ru + q'x + r'u
//   dynamics    x_{k+1} = A x + B u + b
//   input box   lbu <= u <= ubu                        (per component, +-infinity = no bound)
//   state box   lbx(i) <= x(idxbx(i)) <= ubx(i)        for i < nbx <= NBX
//   general     lg(i) <= C.row(i) x + D.row(i) u <= ug(i)   for i < ng
// A state-box or general row marked soft becomes lb - sl <= row <= ub + su with sl, su >= 0 and
// the penalty z (sl + su) + 1/2 Z (sl^2 + su^2), so it can never make the QP infeasible.
// Sizes are fixed at compile time so a solve needs no heap; nbx and ng are run-time counts, rows
// past them are ignored (they must still hold finite numbers, the zero default is fine).
// At the terminal stage N only Q, q, the state box and the C part of the general rows are used.
// NBX, the room for state-box rows, is a dimension of its own (HPIPM's nbx): every row costs
// interior-point work per stage whether it is used or not, and MPC-Curv boxes 3 of its 7 states.
template <int NX, int NU, int NG, int NBX = NX>
struct OcpQpStage {
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  using MatrixXX = Eigen::Matrix<double, NX, NX>;
  using MatrixUX = Eigen::Matrix<double, NU, NX>;
  using MatrixXU = Eigen::Matrix<double, NX, NU>;
  using MatrixUU = Eigen::Matrix<double, NU, NU>;
  using MatrixGX = Eigen::Matrix<double, NG, NX>;
  using MatrixGU = Eigen::Matrix<double, NG, NU>;
  using VectorX = Eigen::Matrix<double, NX, 1>;
  using VectorU = Eigen::Matrix<double, NU, 1>;
  using VectorG = Eigen::Matrix<double, NG, 1>;
  using VectorB = Eigen::Matrix<double, NBX, 1>;

  MatrixXX Q = MatrixXX::Zero();
  MatrixUX S = MatrixUX::Zero();
  MatrixUU R = MatrixUU::Zero();
  VectorX q = VectorX::Zero();
  VectorU r = VectorU::Zero();

  MatrixXX A = MatrixXX::Zero();
  MatrixXU B = MatrixXU::Zero();
  VectorX b = VectorX::Zero();

  VectorU lbu = VectorU::Constant(-kInfinity);
  VectorU ubu = VectorU::Constant(kInfinity);

  int nbx = 0;
  std::array<int, NBX> idxbx{};
  VectorB lbx = VectorB::Constant(-kInfinity);
  VectorB ubx = VectorB::Constant(kInfinity);
  std::array<bool, NBX> soft_bx{};
  VectorB z_bx = VectorB::Zero();  // L1 slack penalty per state-box row
  VectorB Z_bx = VectorB::Zero();  // L2 slack penalty per state-box row

  int ng = 0;
  MatrixGX C = MatrixGX::Zero();
  MatrixGU D = MatrixGU::Zero();
  VectorG lg = VectorG::Constant(-kInfinity);
  VectorG ug = VectorG::Constant(kInfinity);
  std::array<bool, NG> soft_g{};
  VectorG z_g = VectorG::Zero();
  VectorG Z_g = VectorG::Zero();
};

// The whole QP: stages 0..N (N = horizon) and the fixed initial state x_0.
template <int NX, int NU, int NG = 8, int NBX = NX>
struct OcpQp {
  explicit OcpQp(int horizon_steps) : stages(static_cast<std::size_t>(horizon_steps + 1)) {}

  int horizon() const { return static_cast<int>(stages.size()) - 1; }

  Eigen::Matrix<double, NX, 1> x0 = Eigen::Matrix<double, NX, 1>::Zero();
  std::vector<OcpQpStage<NX, NU, NG, NBX>> stages;
};

}  // namespace pitwall
