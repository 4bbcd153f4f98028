// Timing sanity check, not an assertion: the MPC-Curv size (nx = 7, nu = 2, N = 40) with six
// general rows per stage (two of them soft), input boxes and two state boxes.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "solver/qp/ocp_qp_solver.hpp"
#include "tests/unit/qp/ocp_qp_test_problems.hpp"

namespace pitwall {
namespace {

TEST(OcpQpTiming, MpcCurvSizePrintsSolveTime) {
  constexpr int kHorizon = 40;
  constexpr int kRepeats = 200;
  for (const bool warm : {false, true}) {
    std::mt19937 rng(7);
    auto qp = ocp_qp_test::makeRandomLqQp<7, 2, 8>(kHorizon, rng);
    ocp_qp_test::addFeasibleConstraints(qp, 2, 6, 0.3, rng);
    for (int k = 1; k <= kHorizon; ++k) {
      auto& s = qp.stages[static_cast<std::size_t>(k)];
      for (int i = 0; i < 2; ++i) {
        s.soft_g[static_cast<std::size_t>(i)] = true;
        s.z_g(i) = 10.0;
        s.Z_g(i) = 1.0;
      }
    }
    OcpQpSettings settings;
    settings.warm_start = warm;
    OcpQpSolver<7, 2, 8> solver(kHorizon, settings);
    ASSERT_EQ(solver.solve(qp).status, OcpQpStatus::Solved);
    const auto x0 = qp.x0;
    std::vector<double> times_ms;
    times_ms.reserve(kRepeats);
    int iterations = 0;
    for (int i = 0; i < kRepeats; ++i) {
      qp.x0 = x0 * (1.0 + 0.001 * (i % 5));  // a slightly different problem each time
      const auto start = std::chrono::steady_clock::now();
      const OcpQpInfo& info = solver.solve(qp);
      const auto stop = std::chrono::steady_clock::now();
      ASSERT_EQ(info.status, OcpQpStatus::Solved);
      iterations += info.iterations;
      times_ms.push_back(std::chrono::duration<double, std::milli>(stop - start).count());
    }
    std::sort(times_ms.begin(), times_ms.end());
    std::printf(
        "[ qp ] nx=7 nu=2 N=40 ng=6 (%s): median %.3f ms, p90 %.3f ms, max %.3f ms, "
        "%.1f iterations\n",
        warm ? "warm" : "cold", times_ms[kRepeats / 2], times_ms[kRepeats * 9 / 10],
        times_ms.back(), static_cast<double>(iterations) / kRepeats);
  }
}

}  // namespace
}  // namespace pitwall
