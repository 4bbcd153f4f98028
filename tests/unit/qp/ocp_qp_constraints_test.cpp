// Active input boxes, state boxes and general rows: the solution against an independent dense
// solver (input boxes only) and against the KKT conditions computed from the raw data.
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "tests/unit/qp/ocp_qp_test_solvers.hpp"
#include "tests/unit/qp/ocp_qp_dense_reference.hpp"
#include "tests/unit/qp/ocp_qp_kkt_check.hpp"
#include "tests/unit/qp/ocp_qp_test_problems.hpp"

namespace pitwall {
namespace {

constexpr double kKktTolerance = 1e-6;

template <int NX, int NU, int NG>
int countActiveInputBounds(const OcpQp<NX, NU, NG>& qp, const OcpQpSolution<NX, NU, NG>& sol) {
  int active = 0;
  for (int k = 0; k < qp.horizon(); ++k) {
    const auto& s = qp.stages[static_cast<std::size_t>(k)];
    const auto& y = sol.stages[static_cast<std::size_t>(k)];
    for (int i = 0; i < NU; ++i) {
      if (y.u(i) < s.lbu(i) + 1e-6 || y.u(i) > s.ubu(i) - 1e-6) ++active;
    }
  }
  return active;
}

TEST(OcpQpInputBox, MatchesDenseProjectedSolverWithActiveBounds) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    std::mt19937 rng(seed);
    constexpr int kHorizon = 10;
    auto qp = ocp_qp_test::makeRandomLqQp<7, 2, 8>(kHorizon, rng);
    Eigen::VectorXd lower(kHorizon * 2);
    Eigen::VectorXd upper(kHorizon * 2);
    for (int k = 0; k < kHorizon; ++k) {
      auto& s = qp.stages[static_cast<std::size_t>(k)];
      s.r *= 5.0;  // push the optimum outside the boxes
      s.lbu << -0.3, -0.5;
      s.ubu << 0.4, 0.2;
      lower.segment<2>(2 * k) = s.lbu;
      upper.segment<2>(2 * k) = s.ubu;
    }
    OcpQpSolver<7, 2, 8> solver(kHorizon);
    const OcpQpInfo& info = solver.solve(qp);
    ASSERT_EQ(info.status, OcpQpStatus::Solved) << toString(info.status);
    const auto& sol = solver.solution();
    EXPECT_GE(countActiveInputBounds(qp, sol), 4) << "seed " << seed;

    const ocp_qp_test::DenseOcpQp<7, 2, 8> dense(qp);
    const Eigen::VectorXd y = dense.solveWithInputBoxes(lower, upper);
    for (int k = 0; k <= kHorizon; ++k) {
      const auto& stage = sol.stages[static_cast<std::size_t>(k)];
      EXPECT_LT((stage.x - y.segment(dense.x(k), 7)).template lpNorm<Eigen::Infinity>(), 1e-6);
      if (k < kHorizon) {
        EXPECT_LT((stage.u - y.segment(dense.u(k), 2)).template lpNorm<Eigen::Infinity>(), 1e-6);
      }
    }
    EXPECT_NEAR(info.objective, dense.objective(y), 1e-6 * (1.0 + std::abs(info.objective)));
    const auto kkt = ocp_qp_test::kktViolation(qp, sol);
    EXPECT_LT(kkt.worst(), kKktTolerance)
        << "stat " << kkt.stationarity << " primal " << kkt.primal << " dual " << kkt.dual
        << " comp " << kkt.complementarity;
  }
}

TEST(OcpQpInputBox, OneSidedBoundsOnSmallSystem) {
  std::mt19937 rng(21);
  auto qp = ocp_qp_test::makeRandomLqQp<2, 1, 1>(8, rng);
  Eigen::VectorXd lower = Eigen::VectorXd::Constant(8, -1e300);
  Eigen::VectorXd upper = Eigen::VectorXd::Constant(8, 1e300);
  for (int k = 0; k < 8; ++k) {
    auto& s = qp.stages[static_cast<std::size_t>(k)];
    s.r(0) = k % 2 == 0 ? 5.0 : -5.0;
    if (k % 2 == 0) {
      s.lbu(0) = -0.2;  // only a lower bound: the +5 gradient pushes u down onto it
      lower(k) = -0.2;
    } else {
      s.ubu(0) = 0.1;
      upper(k) = 0.1;
    }
  }
  OcpQpSolver<2, 1, 1> solver(8);
  ASSERT_EQ(solver.solve(qp).status, OcpQpStatus::Solved);
  const ocp_qp_test::DenseOcpQp<2, 1, 1> dense(qp);
  const Eigen::VectorXd y = dense.solveWithInputBoxes(lower, upper);
  for (int k = 0; k < 8; ++k) {
    EXPECT_NEAR(solver.solution().stages[static_cast<std::size_t>(k)].u(0), y(dense.u(k)), 1e-6);
  }
  EXPECT_GE(countActiveInputBounds(qp, solver.solution()), 2);
  EXPECT_LT(ocp_qp_test::kktViolation(qp, solver.solution()).worst(), kKktTolerance);
}

// Rows within +-0.3 of a feasible trajectory: many general rows bind. With the state boxes
// narrowed to +-0.02 the state boxes bind instead. Both must satisfy the KKT conditions.
void expectActiveRowsSatisfyKkt(bool narrow_state_boxes, const OcpQpSettings& settings = {}) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    std::mt19937 rng(100 + seed);
    constexpr int kHorizon = 15;
    auto qp = ocp_qp_test::makeRandomLqQp<7, 2, 8>(kHorizon, rng);
    ocp_qp_test::addFeasibleConstraints(qp, 3, 6, 0.3, rng);
    if (narrow_state_boxes) {
      for (auto& stage : qp.stages) {
        for (int i = 0; i < stage.nbx; ++i) {
          const double centre = 0.5 * (stage.lbx(i) + stage.ubx(i));
          stage.lbx(i) = centre - 0.02;
          stage.ubx(i) = centre + 0.02;
        }
      }
    }
    OcpQpSolver<7, 2, 8> solver(kHorizon, settings);
    const OcpQpInfo& info = solver.solve(qp);
    ASSERT_EQ(info.status, OcpQpStatus::Solved) << toString(info.status) << " seed " << seed;
    const auto& sol = solver.solution();
    const auto kkt = ocp_qp_test::kktViolation(qp, sol);
    EXPECT_LT(kkt.worst(), kKktTolerance)
        << "stat " << kkt.stationarity << " primal " << kkt.primal << " dual " << kkt.dual
        << " comp " << kkt.complementarity;
    int active_general = 0;
    int active_state = 0;
    for (const auto& stage : sol.stages) {
      active_general += static_cast<int>(
          ((stage.lam_lg.array() > 1e-4) || (stage.lam_ug.array() > 1e-4)).count());
      active_state += static_cast<int>(
          ((stage.lam_lbx.array() > 1e-4) || (stage.lam_ubx.array() > 1e-4)).count());
    }
    if (narrow_state_boxes) {
      EXPECT_GE(active_state, 5) << "seed " << seed;
    } else {
      EXPECT_GE(active_general, 5) << "seed " << seed;
    }
    std::printf("[ qp ] seed %u: %d iterations, %d general and %d state rows active\n", seed,
                info.iterations, active_general, active_state);
  }
}

TEST(OcpQpGeneral, ActiveGeneralRowsSatisfyKkt) {
  expectActiveRowsSatisfyKkt(false);
}

TEST(OcpQpGeneral, ActiveStateBoxesSatisfyKkt) {
  expectActiveRowsSatisfyKkt(true);
}

// Split primal and dual step lengths change the path, not the solution.
TEST(OcpQpGeneral, ActiveRowsSatisfyKktWithSplitStepLengths) {
  OcpQpSettings split;
  split.split_step = true;
  expectActiveRowsSatisfyKkt(false, split);
  expectActiveRowsSatisfyKkt(true, split);
}

TEST(OcpQpGeneral, TerminalGeneralRowUsesStateOnly) {
  // min 1/2 |x_1|^2 - 3 x_1(0)  s.t. x_1 = x_0 + u, x_1(0) + x_1(1) <= 1 at the terminal stage.
  OcpQp<2, 2, 1> qp(1);
  auto& s0 = qp.stages[0];
  s0.A.setIdentity();
  s0.B.setIdentity();
  s0.R = 1e-6 * Eigen::Matrix2d::Identity();
  auto& s1 = qp.stages[1];
  s1.Q.setIdentity();
  s1.q << -3.0, 0.0;
  s1.ng = 1;
  s1.C << 1.0, 1.0;
  s1.D << 100.0, 100.0;  // must be ignored at the terminal stage
  s1.ug(0) = 1.0;
  OcpQpSolver<2, 2, 1> solver(1);
  ASSERT_EQ(solver.solve(qp).status, OcpQpStatus::Solved);
  // Projection of (3, 0) onto x0 + x1 <= 1: (2, -1), multiplier 1 (up to the tiny R).
  const auto& x1 = solver.solution().stages[1].x;
  EXPECT_NEAR(x1(0), 2.0, 1e-5);
  EXPECT_NEAR(x1(1), -1.0, 1e-5);
  EXPECT_NEAR(solver.solution().stages[1].lam_ug(0), 1.0, 1e-5);
}

}  // namespace
}  // namespace pitwall
