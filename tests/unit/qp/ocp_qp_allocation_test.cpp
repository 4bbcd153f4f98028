// solve() must not touch the heap once the solver is constructed (allocation_counter.hpp).
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "tests/unit/qp/ocp_qp_test_solvers.hpp"
#include "tests/unit/qp/allocation_counter.hpp"
#include "tests/unit/qp/ocp_qp_test_problems.hpp"

namespace pitwall {
namespace {

TEST(OcpQpAllocation, CounterSeesAllocations) {
  // Guards the test itself: a counted window must notice a vector and an Eigen heap matrix.
  long seen = 0;
  {
    test::AllocationWindow window;
    std::vector<double> v(16);
    Eigen::MatrixXd m(8, 8);
    m.setZero();
    v[0] = m(0, 0);
    seen = window.count();
  }
  EXPECT_GE(seen, test::countsMalloc() ? 2 : 1);
}

TEST(OcpQpAllocation, SolveAllocatesNothing) {
  constexpr int kHorizon = 40;
  std::mt19937 rng(3);
  auto qp = ocp_qp_test::makeRandomLqQp<7, 2, 8>(kHorizon, rng);
  ocp_qp_test::addFeasibleConstraints(qp, 2, 6, 0.3, rng);
  for (int k = 1; k <= kHorizon; ++k) {
    auto& s = qp.stages[static_cast<std::size_t>(k)];
    s.soft_g[0] = true;
    s.z_g(0) = 10.0;
    s.Z_g(0) = 1.0;
    s.soft_bx[0] = true;
    s.z_bx(0) = 10.0;
  }
  OcpQpSettings settings;
  OcpQpSolver<7, 2, 8> solver(kHorizon, settings);
  ASSERT_EQ(solver.solve(qp).status, OcpQpStatus::Solved);  // warm-up

  long allocations = 0;
  OcpQpStatus cold = OcpQpStatus::MaxIterations;
  OcpQpStatus warm = OcpQpStatus::MaxIterations;
  {
    test::AllocationWindow window;
    cold = solver.solve(qp).status;
    settings.warm_start = true;
    solver.setSettings(settings);
    solver.shiftSolution();
    qp.x0 *= 1.01;
    warm = solver.solve(qp).status;
    allocations = window.count();
  }
  EXPECT_EQ(cold, OcpQpStatus::Solved);
  EXPECT_EQ(warm, OcpQpStatus::Solved);
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace pitwall
