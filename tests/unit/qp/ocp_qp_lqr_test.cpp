// Unconstrained LQ problems: the Riccati-based solver against a dense KKT solve.
#include <limits>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/unit/qp/ocp_qp_test_solvers.hpp"
#include "tests/unit/qp/ocp_qp_dense_reference.hpp"
#include "tests/unit/qp/ocp_qp_kkt_check.hpp"
#include "tests/unit/qp/ocp_qp_test_problems.hpp"

namespace pitwall {
namespace {

using ocp_qp_test::DenseOcpQp;

template <int NX, int NU>
void expectMatchesDenseKkt(int horizon, unsigned seed) {
  std::mt19937 rng(seed);
  const auto qp = ocp_qp_test::makeRandomLqQp<NX, NU, 8>(horizon, rng);
  OcpQpSolver<NX, NU, 8> solver(horizon);
  const OcpQpInfo& info = solver.solve(qp);
  ASSERT_EQ(info.status, OcpQpStatus::Solved) << toString(info.status);
  // No inequalities: one Newton step is exact (a second may polish the regularization bias).
  EXPECT_LE(info.iterations, 2);

  const DenseOcpQp<NX, NU, 8> dense(qp);
  const Eigen::VectorXd y = dense.solveWithoutInequalities();
  const auto& sol = solver.solution();
  for (int k = 0; k <= horizon; ++k) {
    const auto& stage = sol.stages[static_cast<std::size_t>(k)];
    EXPECT_LT((stage.x - y.segment(dense.x(k), NX)).norm(), 1e-7 * (1.0 + y.norm()))
        << "x at stage " << k << ", N = " << horizon;
    if (k < horizon) {
      EXPECT_LT((stage.u - y.segment(dense.u(k), NU)).norm(), 1e-7 * (1.0 + y.norm()))
          << "u at stage " << k << ", N = " << horizon;
    }
  }
  EXPECT_NEAR(info.objective, dense.objective(y), 1e-7 * (1.0 + std::abs(info.objective)));
  EXPECT_LT(ocp_qp_test::kktViolation(qp, sol).worst(), 1e-7);
}

TEST(OcpQpLqr, MatchesDenseKktForVariousHorizons) {
  for (int horizon : {1, 2, 5, 17, 40}) {
    for (unsigned seed = 1; seed <= 3; ++seed) expectMatchesDenseKkt<7, 2>(horizon, seed);
  }
}

TEST(OcpQpLqr, MatchesDenseKktForSmallDimensions) {
  for (int horizon : {1, 3, 10}) {
    expectMatchesDenseKkt<1, 1>(horizon, 11);
    expectMatchesDenseKkt<3, 1>(horizon, 12);
    expectMatchesDenseKkt<2, 3>(horizon, 13);
  }
}

TEST(OcpQpLqr, RejectsMismatchedHorizonAndNonFiniteData) {
  std::mt19937 rng(5);
  auto qp = ocp_qp_test::makeRandomLqQp<3, 1, 8>(6, rng);
  OcpQpSolver<3, 1, 8> wrong_horizon(5);
  EXPECT_EQ(wrong_horizon.solve(qp).status, OcpQpStatus::InvalidProblem);
  OcpQpSolver<3, 1, 8> solver(6);
  qp.stages[2].A(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.solve(qp).status, OcpQpStatus::InvalidProblem);
  qp.stages[2].A(0, 1) = 0.0;
  qp.stages[3].lbu(0) = 1.0;
  qp.stages[3].ubu(0) = -1.0;
  EXPECT_EQ(solver.solve(qp).status, OcpQpStatus::InvalidProblem);
  using SmallSolver = OcpQpSolver<3, 1>;
  EXPECT_THROW(SmallSolver(0), std::invalid_argument);
}

}  // namespace
}  // namespace pitwall
