// Soft constraints: a state bound that no input can satisfy is paid for by its slack instead of
// making the QP infeasible; the slack-penalty trade-off matches hand-computed optima.
#include <gtest/gtest.h>

#include "tests/unit/qp/ocp_qp_test_solvers.hpp"
#include "tests/unit/qp/ocp_qp_kkt_check.hpp"

namespace pitwall {
namespace {

using ScalarQp = OcpQp<1, 1, 1>;

// N = 1, x_1 = x_0 + u, x_0 = 0, cost 1/2 u^2, lbu <= u <= ubu, soft x_1 >= 2 with penalty
// z s + 1/2 Z s^2. Minimizing 1/2 u^2 + z (2 - u) + Z/2 (2 - u)^2 gives u = (z + 2 Z) / (1 + Z)
// when that is inside the box and leaves s = 2 - u > 0.
ScalarQp scalarSoftLowerBound(double bound, double ubu, double z, double Z) {
  ScalarQp qp(1);
  auto& s0 = qp.stages[0];
  s0.A(0, 0) = 1.0;
  s0.B(0, 0) = 1.0;
  s0.R(0, 0) = 1.0;
  s0.lbu(0) = -ubu;
  s0.ubu(0) = ubu;
  auto& s1 = qp.stages[1];
  s1.nbx = 1;
  s1.idxbx[0] = 0;
  s1.lbx(0) = bound;
  s1.soft_bx[0] = true;
  s1.z_bx(0) = z;
  s1.Z_bx(0) = Z;
  return qp;
}

struct ScalarCase {
  double bound, ubu, z, Z;
  double expected_u, expected_slack, expected_objective;
};

TEST(OcpQpSoft, ScalarTradeOffMatchesHandSolution) {
  const ScalarCase cases[] = {
      // Interior optimum of the L1 + L2 trade-off: u = (0.5 + 2) / 2, s = 0.75.
      {2.0, 3.0, 0.5, 1.0, 1.25, 0.75, 0.5 * 1.25 * 1.25 + 0.5 * 0.75 + 0.5 * 0.75 * 0.75},
      // The input box binds first: u = 1, the rest of the violation is slack.
      {2.0, 1.0, 0.5, 1.0, 1.0, 1.0, 0.5 + 0.5 + 0.5},
      // L1 only: u = z = 0.5, slack 1.5.
      {2.0, 3.0, 0.5, 0.0, 0.5, 1.5, 0.125 + 0.75},
      // Exact penalty on a feasible bound: the L1 weight exceeds the multiplier, slack is zero.
      {0.5, 1.0, 5.0, 0.0, 0.5, 0.0, 0.125},
  };
  for (const ScalarCase& c : cases) {
    const ScalarQp qp = scalarSoftLowerBound(c.bound, c.ubu, c.z, c.Z);
    OcpQpSolver<1, 1, 1> solver(1);
    const OcpQpInfo& info = solver.solve(qp);
    ASSERT_EQ(info.status, OcpQpStatus::Solved) << toString(info.status);
    const auto& sol = solver.solution();
    EXPECT_NEAR(sol.stages[0].u(0), c.expected_u, 1e-7) << "z " << c.z << " Z " << c.Z;
    EXPECT_NEAR(sol.stages[1].slack_lbx(0), c.expected_slack, 1e-7) << "z " << c.z;
    EXPECT_NEAR(sol.stages[1].slack_ubx(0), 0.0, 1e-12);  // no upper bound: no slack there
    EXPECT_NEAR(info.objective, c.expected_objective, 1e-7);
    EXPECT_LT(ocp_qp_test::kktViolation(qp, sol).worst(), 1e-7);
  }
}

TEST(OcpQpSoft, ScalarUpperBoundMirrorsLowerBound) {
  ScalarQp qp = scalarSoftLowerBound(2.0, 3.0, 0.5, 1.0);
  auto& s1 = qp.stages[1];
  s1.lbx(0) = -OcpQpStage<1, 1, 1>::kInfinity;
  s1.ubx(0) = -2.0;
  OcpQpSolver<1, 1, 1> solver(1);
  ASSERT_EQ(solver.solve(qp).status, OcpQpStatus::Solved);
  EXPECT_NEAR(solver.solution().stages[0].u(0), -1.25, 1e-7);
  EXPECT_NEAR(solver.solution().stages[1].slack_ubx(0), 0.75, 1e-7);
  EXPECT_NEAR(solver.solution().stages[1].lam_ubx(0), 0.5 + 0.75, 1e-7);
}

// N = 5, x_{k+1} = x_k + u_k, |u| <= 1, cost 1/2 u^2, x_0 = 0: soft x_2 >= 2.5 (unreachable,
// at most 2) and soft x_4 >= 3 (reachable), both with the exact L1 weight z = 10. Optimum:
// u = (1, 1, 0.5, 0.5, 0), slack 0.5 at stage 2 and none at stage 4.
OcpQp<1, 1, 1> unreachableScalarBound(bool soft) {
  OcpQp<1, 1, 1> qp(5);
  for (int k = 0; k < 5; ++k) {
    auto& s = qp.stages[static_cast<std::size_t>(k)];
    s.A(0, 0) = 1.0;
    s.B(0, 0) = 1.0;
    s.R(0, 0) = 1.0;
    s.lbu(0) = -1.0;
    s.ubu(0) = 1.0;
  }
  for (const auto& [k, bound] : {std::pair{2, 2.5}, std::pair{4, 3.0}}) {
    auto& s = qp.stages[static_cast<std::size_t>(k)];
    s.nbx = 1;
    s.idxbx[0] = 0;
    s.lbx(0) = bound;
    s.soft_bx[0] = soft;
    s.z_bx(0) = 10.0;
  }
  return qp;
}

TEST(OcpQpSoft, UnreachableStateBoundGetsSlackOnlyWhereInfeasible) {
  const auto qp = unreachableScalarBound(true);
  OcpQpSolver<1, 1, 1> solver(5);
  ASSERT_EQ(solver.solve(qp).status, OcpQpStatus::Solved);
  const auto& sol = solver.solution();
  const double expected_u[] = {1.0, 1.0, 0.5, 0.5, 0.0};
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(sol.stages[static_cast<std::size_t>(k)].u(0), expected_u[k], 1e-7) << k;
  }
  EXPECT_NEAR(sol.stages[2].slack_lbx(0), 0.5, 1e-7);
  EXPECT_NEAR(sol.stages[4].slack_lbx(0), 0.0, 1e-7);
  EXPECT_NEAR(sol.stages[4].lam_lbx(0), 0.5, 1e-7);  // marginal input cost, below z
  EXPECT_LT(ocp_qp_test::kktViolation(qp, sol).worst(), 1e-7);
}

TEST(OcpQpSoft, SameBoundHardIsNotReportedSolved) {
  const auto qp = unreachableScalarBound(false);
  OcpQpSolver<1, 1, 1> solver(5);
  EXPECT_NE(solver.solve(qp).status, OcpQpStatus::Solved);
}

// Full size: x_{k+1} = x_k + [u; 0] (the first two states integrate the inputs), |u| <= 1.
// x_3(0) >= x_0(0) + 4 cannot be reached (at most +3); soft general and box rows elsewhere are
// reachable. Only the unreachable row may carry slack, and exactly 1.
TEST(OcpQpSoft, FullSizeSlackExactlyWhereExpected) {
  constexpr int kHorizon = 8;
  OcpQp<7, 2, 8> qp(kHorizon);
  qp.x0 << 0.3, -0.2, 0.1, 0.0, 0.5, -0.4, 0.2;
  for (int k = 0; k <= kHorizon; ++k) {
    auto& s = qp.stages[static_cast<std::size_t>(k)];
    s.Q = 0.1 * Eigen::Matrix<double, 7, 7>::Identity();
    s.R = Eigen::Matrix2d::Identity();
    s.A.setIdentity();
    s.B.setZero();
    s.B(0, 0) = 1.0;
    s.B(1, 1) = 1.0;
    s.lbu.setConstant(-1.0);
    s.ubu.setConstant(1.0);
    if (k == 0) continue;
    s.nbx = 1;
    s.idxbx[0] = 1;
    s.lbx(0) = -5.0;
    s.ubx(0) = 5.0;
    s.soft_bx[0] = true;
    s.z_bx(0) = 100.0;
    s.Z_bx(0) = 1.0;
    s.ng = 1;
    s.C(0, 0) = 1.0;
    s.C(0, 1) = 1.0;
    s.lg(0) = -6.0;
    s.ug(0) = 6.0;
    s.soft_g[0] = true;
    s.z_g(0) = 100.0;
    s.Z_g(0) = 1.0;
  }
  auto& s3 = qp.stages[3];
  s3.nbx = 2;
  s3.idxbx[1] = 0;
  s3.lbx(1) = qp.x0(0) + 4.0;
  s3.soft_bx[1] = true;
  s3.z_bx(1) = 100.0;
  s3.Z_bx(1) = 1.0;

  OcpQpSolver<7, 2, 8> solver(kHorizon);
  const OcpQpInfo& info = solver.solve(qp);
  ASSERT_EQ(info.status, OcpQpStatus::Solved) << toString(info.status);
  const auto& sol = solver.solution();
  for (int k = 0; k <= kHorizon; ++k) {
    const auto& y = sol.stages[static_cast<std::size_t>(k)];
    const double expected = k == 3 ? 1.0 : 0.0;
    EXPECT_NEAR(y.slack_lbx(1), expected, 1e-7) << "stage " << k;
    EXPECT_NEAR(y.slack_lbx(0), 0.0, 1e-7) << "stage " << k;
    EXPECT_NEAR(y.slack_ubx.norm(), 0.0, 1e-7) << "stage " << k;
    EXPECT_NEAR(y.slack_lg.norm() + y.slack_ug.norm(), 0.0, 1e-7) << "stage " << k;
    if (k < 3) {
      EXPECT_NEAR(y.u(0), 1.0, 1e-7) << "stage " << k;
    }
  }
  EXPECT_LT(ocp_qp_test::kktViolation(qp, sol).worst(), 1e-6);
}

}  // namespace
}  // namespace pitwall
