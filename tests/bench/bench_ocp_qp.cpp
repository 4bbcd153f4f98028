// Solve time of the stage-wise QP solver at MPC-Curv's size (nx = 7, nu = 2, N = 40) with six
// general rows per stage (two of them soft), input boxes and two state boxes, cold and warm
// started: median, p90 and max over --repeats solves of slightly different problems. Prints one
// JSON line per start; exits 1 if a solve fails.
//   build/bin/bench_ocp_qp [--repeats K]
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/qp/ocp_qp_solver.hpp"
#include "tests/unit/qp/ocp_qp_test_problems.hpp"

namespace {

constexpr int kHorizon = 40;

int run(int repeats) {
  using namespace pitwall;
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
    if (solver.solve(qp).status != OcpQpStatus::Solved) {
      std::cerr << "bench_ocp_qp: the first solve failed\n";
      return 1;
    }
    const auto x0 = qp.x0;
    std::vector<double> times_ms;
    times_ms.reserve(static_cast<std::size_t>(repeats));
    long iterations = 0;
    for (int i = 0; i < repeats; ++i) {
      qp.x0 = x0 * (1.0 + 0.001 * (i % 5));  // a slightly different problem each time
      const auto start = std::chrono::steady_clock::now();
      const OcpQpInfo& info = solver.solve(qp);
      const auto stop = std::chrono::steady_clock::now();
      if (info.status != OcpQpStatus::Solved) {
        std::cerr << "bench_ocp_qp: solve " << i << " failed: " << toString(info.status) << "\n";
        return 1;
      }
      iterations += info.iterations;
      times_ms.push_back(std::chrono::duration<double, std::milli>(stop - start).count());
    }
    std::sort(times_ms.begin(), times_ms.end());
    const auto n = times_ms.size();
    std::cout << nlohmann::json{{"start", warm ? "warm" : "cold"},
                                {"nx", 7}, {"nu", 2}, {"horizon", kHorizon}, {"ng", 6},
                                {"repeats", repeats},
                                {"solve_ms",
                                 {{"median", times_ms[n / 2]},
                                  {"p90", times_ms[n * 9 / 10]},
                                  {"max", times_ms.back()}}},
                                {"iterations_mean", static_cast<double>(iterations) / repeats}}
                     .dump()
              << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 200;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--repeats" && i + 1 < argc) {
      repeats = std::atoi(argv[++i]);
    } else {
      std::cerr << "usage: bench_ocp_qp [--repeats K]\n";
      return 2;
    }
  }
  if (repeats < 1) {
    std::cerr << "bench_ocp_qp: --repeats must be at least 1\n";
    return 2;
  }
  return run(repeats);
}
