// MPC-Curv's QP with split primal and dual step lengths (MpcOptions::qp_split_step): on with the
// car model, off with the paper's; on the car's QPs the same solutions in fewer iterations.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "solver/mpc/mpc_curv.hpp"
#include "solver/mpc/mpc_qp.hpp"
#include "solver/raceline/reference_path.hpp"
#include "solver/sim/plant.hpp"
#include "solver/sim/simulator.hpp"
#include "tests/unit/mpc/fsg_fixture.hpp"

namespace pitwall {
namespace {

using test::fsg;
using test::FsgSetup;

TEST(MpcSplitStep, OnWithTheCarModelOffWithThePapersUnlessSet) {
  MpcOptions options;
  options.model = ModelKind::Paper;
  EXPECT_FALSE(qpSettingsOf(options).split_step);
  options.model = ModelKind::Car;
  EXPECT_TRUE(qpSettingsOf(options).split_step);
  options.qp_split_step = false;
  EXPECT_FALSE(qpSettingsOf(options).split_step);
  options.model = ModelKind::Paper;
  options.qp_split_step = true;
  EXPECT_TRUE(qpSettingsOf(options).split_step);

  // The controller's QP solver runs with them.
  const FsgSetup& f = fsg();
  const ReferencePath ref = ReferencePath::fromRaceLine(f.line, f.track);
  MpcOptions car;
  car.model = ModelKind::Car;
  EXPECT_TRUE(MpcCurv(f.vehicle, ref, car).qpSettings().split_step);
  MpcOptions paper;
  paper.model = ModelKind::Paper;
  EXPECT_FALSE(MpcCurv(f.vehicle, ref, paper).qpSettings().split_step);
  car.qp_split_step = false;
  EXPECT_FALSE(MpcCurv(f.vehicle, ref, car).qpSettings().split_step);
}

// The car-model controller's QPs along 80 steps of a flying FSG lap, each solved by two engines
// warm-started from their own shifted solution and multipliers, as the controller does: one with
// split step lengths, one without. Both converge to the same tolerance, so their plans agree;
// the split one takes fewer iterations.
TEST(MpcSplitStep, TheCarsQpsHaveTheSameSolutionsInFewerIterations) {
  const FsgSetup& f = fsg();
  const ReferencePath ref = ReferencePath::fromRaceLine(f.line, f.track);
  MpcOptions options = withCarSettings(MpcOptions{});
  options.model = ModelKind::Car;
  MpcCurv mpc(f.vehicle, ref, options);
  OcpQpSettings common = options.qp;
  common.split_step = false;
  OcpQpSettings split = common;
  split.split_step = true;
  auto with_common = makeMpcQpEngine(options.horizon, common);
  auto with_split = makeMpcQpEngine(options.horizon, split);

  PlantState ps = plantFromCarState(f.track, flyingStart(f.line, f.vehicle));
  double t = 0.0;
  int iterations_common = 0;
  int iterations_split = 0;
  double largest_difference = 0.0;
  double largest_objective_difference = 0.0;
  for (int step = 0; step < 80; ++step) {
    const ControlOutput out = mpc.control(carStateFromPlant(f.track, ps, t));
    const MpcQp& qp = mpc.lastQp();
    if (step > 0) {
      with_common->shiftSolution();
      with_split->shiftSolution();
    }
    const OcpQpInfo a = with_common->solve(qp);
    const OcpQpInfo b = with_split->solve(qp);
    ASSERT_EQ(a.status, OcpQpStatus::Solved) << "step " << step;
    ASSERT_EQ(b.status, OcpQpStatus::Solved) << "step " << step;
    iterations_common += a.iterations;
    iterations_split += b.iterations;
    largest_objective_difference =
        std::max(largest_objective_difference,
                 std::abs(a.objective - b.objective) / (1.0 + std::abs(a.objective)));
    for (int k = 0; k <= options.horizon; ++k) {
      const auto& sa = with_common->solution().stages[static_cast<std::size_t>(k)];
      const auto& sb = with_split->solution().stages[static_cast<std::size_t>(k)];
      largest_difference = std::max({largest_difference, (sa.x - sb.x).lpNorm<Eigen::Infinity>(),
                                     (sa.u - sb.u).lpNorm<Eigen::Infinity>()});
    }
    ps = stepPlant(f.track, f.vehicle, ps, out.u, 0.025, 10);
    t += 0.025;
  }
  std::printf(
      "[ mpc ] car model, 80 FSG steps: %d QP iterations with split step lengths, %d "
      "with one; objectives within %.1e (relative), plans within %.1e\n",
      iterations_split, iterations_common, largest_objective_difference, largest_difference);
  EXPECT_LT(largest_objective_difference, 1e-7);
  EXPECT_LT(largest_difference, 1e-3);
  EXPECT_LT(iterations_split, iterations_common);
}

}  // namespace
}  // namespace pitwall
