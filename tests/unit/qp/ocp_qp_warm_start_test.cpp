// Warm starting from the previous primal solution must save iterations on a nearby problem.
#include <cstdio>
#include <random>
#include <utility>

#include <gtest/gtest.h>

#include "tests/unit/qp/ocp_qp_test_solvers.hpp"
#include "tests/unit/qp/ocp_qp_kkt_check.hpp"
#include "tests/unit/qp/ocp_qp_test_problems.hpp"

namespace pitwall {
namespace {

OcpQp<7, 2, 8> constrainedProblem(int horizon, unsigned seed) {
  std::mt19937 rng(seed);
  auto qp = ocp_qp_test::makeRandomLqQp<7, 2, 8>(horizon, rng);
  ocp_qp_test::addFeasibleConstraints(qp, 2, 6, 0.3, rng);
  return qp;
}

TEST(OcpQpWarmStart, PerturbedProblemNeedsFewerIterations) {
  constexpr int kHorizon = 30;
  int total_cold = 0;
  int total_warm = 0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    auto qp = constrainedProblem(kHorizon, seed);
    OcpQpSolver<7, 2, 8> solver(kHorizon);
    ASSERT_EQ(solver.solve(qp).status, OcpQpStatus::Solved);

    std::mt19937 rng(1000 + seed);
    for (auto& stage : qp.stages) stage.q += ocp_qp_test::randomMatrix<7, 1>(rng, 0.01);
    qp.x0 += ocp_qp_test::randomMatrix<7, 1>(rng, 0.005);

    OcpQpSolver<7, 2, 8> cold_solver(kHorizon);
    const OcpQpInfo cold = cold_solver.solve(qp);
    OcpQpSettings settings;
    settings.warm_start = true;
    solver.setSettings(settings);
    const OcpQpInfo warm = solver.solve(qp);
    ASSERT_EQ(cold.status, OcpQpStatus::Solved);
    ASSERT_EQ(warm.status, OcpQpStatus::Solved);
    EXPECT_NEAR(warm.objective, cold.objective, 1e-6 * (1.0 + std::abs(cold.objective)));
    EXPECT_LT(ocp_qp_test::kktViolation(qp, solver.solution()).worst(), 1e-6);
    EXPECT_LE(warm.iterations, cold.iterations) << "seed " << seed;
    total_cold += cold.iterations;
    total_warm += warm.iterations;
  }
  std::printf("[ qp ] warm start: %d iterations in total vs %d cold (5 problems)\n", total_warm,
              total_cold);
  EXPECT_LT(total_warm, total_cold);
}

// Receding horizon on a time-invariant problem: apply u_0, shift, re-solve warm with `settings`
// and cold beside it. State and general rows are soft (as in MPC-Curv) because x_0 may start
// outside them. Returns the warm and the cold iterations summed over the steps.
std::pair<int, int> recedingHorizonIterations(const OcpQpSettings& settings) {
  constexpr int kHorizon = 20;
  auto qp = constrainedProblem(kHorizon, 42);
  auto stage = qp.stages[1];
  stage.b.setZero();
  stage.lbu.setConstant(-0.5);
  stage.ubu.setConstant(0.5);
  stage.lbx.setConstant(-0.3);
  stage.ubx.setConstant(0.3);
  stage.lg.setConstant(-0.3);
  stage.ug.setConstant(0.3);
  stage.soft_bx.fill(true);
  stage.soft_g.fill(true);
  stage.z_bx.setConstant(10.0);
  stage.Z_bx.setConstant(1.0);
  stage.z_g.setConstant(10.0);
  stage.Z_g.setConstant(1.0);
  for (int k = 0; k <= kHorizon; ++k) qp.stages[static_cast<std::size_t>(k)] = stage;
  qp.stages[0].nbx = 0;
  OcpQpSolver<7, 2, 8> warm_solver(kHorizon, settings);
  OcpQpSolver<7, 2, 8> cold_solver(kHorizon);
  EXPECT_EQ(warm_solver.solve(qp).status, OcpQpStatus::Solved);
  int total_cold = 0;
  int total_warm = 0;
  for (int step = 0; step < 10; ++step) {
    const auto& sol = warm_solver.solution();
    const auto& s0 = qp.stages[0];
    qp.x0 = s0.A * qp.x0 + s0.B * sol.stages[0].u + s0.b;
    warm_solver.shiftSolution();
    const OcpQpInfo warm = warm_solver.solve(qp);
    const OcpQpInfo cold = cold_solver.solve(qp);
    EXPECT_EQ(warm.status, OcpQpStatus::Solved) << "step " << step;
    EXPECT_EQ(cold.status, OcpQpStatus::Solved) << "step " << step;
    EXPECT_NEAR(warm.objective, cold.objective, 1e-6 * (1.0 + std::abs(cold.objective)))
        << "step " << step;
    for (int k = 0; k <= kHorizon; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      EXPECT_LT((warm_solver.solution().stages[ks].x - cold_solver.solution().stages[ks].x)
                    .lpNorm<Eigen::Infinity>(),
                1e-6)
          << "step " << step << " stage " << k;
    }
    total_cold += cold.iterations;
    total_warm += warm.iterations;
  }
  return {total_warm, total_cold};
}

TEST(OcpQpWarmStart, ShiftedSolutionInRecedingHorizonLoop) {
  OcpQpSettings settings;
  settings.warm_start = true;
  const auto [warm, cold] = recedingHorizonIterations(settings);
  std::printf("[ qp ] receding horizon: %d warm vs %d cold iterations over 10 steps\n", warm, cold);
  EXPECT_LT(warm, cold);
}

TEST(OcpQpWarmStart, ShiftedMultipliersSaveIterationsOverThePrimalAlone) {
  // The multipliers shift with the primal (shiftSolution), so the rows that were active start
  // with their multipliers rather than at the centring value: the same solutions, fewer
  // iterations (MPC-Curv's default; on FSG's closed loop 20% fewer, docs/mpc.md).
  OcpQpSettings primal;
  primal.warm_start = true;
  OcpQpSettings duals = primal;
  duals.warm_start_duals = true;
  const int primal_only = recedingHorizonIterations(primal).first;
  const auto [with_duals, cold] = recedingHorizonIterations(duals);
  std::printf("[ qp ] receding horizon: %d with shifted multipliers, %d primal only, %d cold\n",
              with_duals, primal_only, cold);
  EXPECT_LT(with_duals, primal_only);
}

TEST(OcpQpWarmStart, SplitStepLengthsSaveIterationsOverOneCommonLength) {
  // A warm start's multipliers come from the previous solution: with one step length, a side
  // whose multiplier heads for zero holds back the primal step too. Split lengths reach the
  // same solutions (recedingHorizonIterations compares each with a cold solve) in fewer
  // iterations (MPC-Curv with the car model: 11% fewer over FSG's ten laps, docs/mpc.md).
  OcpQpSettings common;
  common.warm_start = true;
  common.warm_start_duals = true;
  OcpQpSettings split = common;
  split.split_step = true;
  const int with_common = recedingHorizonIterations(common).first;
  const int with_split = recedingHorizonIterations(split).first;
  std::printf("[ qp ] receding horizon: %d iterations with split step lengths, %d with one\n",
              with_split, with_common);
  EXPECT_LT(with_split, with_common);
}

}  // namespace
}  // namespace pitwall
