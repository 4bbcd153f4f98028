// The points of a sweep and the chains they are solved in (sweep_plan.hpp), and continueLto,
// the step from one point to the next, against cold solves of the same cars: within 0.01%.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "solver/lto/lto_solver.hpp"
#include "solver/lto/sweep_plan.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "tests/unit/raceline/fsg_race_line.hpp"

namespace pitwall {
namespace {

TEST(SweepPlan, LinspaceHitsBothEndsAsWritten) {
  const std::vector<double> v = linspace(1.2, 1.8, 7);
  ASSERT_EQ(v.size(), 7u);
  EXPECT_EQ(v.front(), 1.2);
  EXPECT_EQ(v.back(), 1.8);
  EXPECT_NEAR(v[3], 1.5, 1e-15);
  EXPECT_EQ(linspace(5, 9, 1), std::vector<double>{5});
  EXPECT_THROW(linspace(0, 1, 0), std::invalid_argument);
}

TEST(SweepPlan, ParsesKeyFromToPointsAndNamesWhatIsWrong) {
  const SweepAxis a = parseSweepAxis("tire_front.D=1.2:1.8:7");
  EXPECT_EQ(a.key, "tire_front.D");
  EXPECT_EQ(a.values, linspace(1.2, 1.8, 7));
  EXPECT_EQ(parseSweepAxis("mass_kg=200").values, std::vector<double>{200});
  for (const char* bad : {"mass_kg", "=1:2:3", "mass_kg=1:2", "mass_kg=a:2:3", "mass_kg=1:2:0",
                          "mass_kg=1:2:2.5", "mass_kg=1:2:3:4", "mass_kg=1:inf:3"}) {
    EXPECT_THROW(parseSweepAxis(bad), std::invalid_argument) << bad;
  }
  try {
    parseSweepAxis("mass_kg=150:x:11");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the end 'x'"), std::string::npos) << e.what();
  }
}

TEST(SweepPlan, TheSnakeVisitsEveryPointOnceEachStepOneNeighbour) {
  for (const std::vector<int>& sizes :
       std::vector<std::vector<int>>{{11}, {7, 7}, {2, 5}, {20, 20}, {1, 3}}) {
    const std::vector<int> order = snakeOrder(sizes);
    const int n1 = sizes.size() == 2 ? sizes[1] : 1;
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], static_cast<int>(i));
    for (std::size_t i = 1; i < order.size(); ++i) {
      const int d0 = std::abs(order[i] / n1 - order[i - 1] / n1);
      const int d1 = std::abs(order[i] % n1 - order[i - 1] % n1);
      EXPECT_EQ(d0 + d1, 1) << "step " << i << " of " << sizes[0] << "x" << n1;
    }
  }
}

TEST(SweepPlan, ChainsCutTheSnakeIntoNearlyEqualPiecesOfAtMostSix) {
  const auto chains = sweepChains({7, 7});
  ASSERT_EQ(chains.size(), 9u);  // ceil(49 / 6)
  std::vector<int> joined;
  for (const auto& c : chains) {
    EXPECT_GE(c.size(), 5u);
    EXPECT_LE(c.size(), static_cast<std::size_t>(kMaxPointsPerChain));
    joined.insert(joined.end(), c.begin(), c.end());
  }
  EXPECT_EQ(joined, snakeOrder({7, 7}));
  EXPECT_EQ(sweepChains({11}).size(), 2u);
  EXPECT_EQ(sweepChains({1}).size(), 1u);
  const std::vector<SweepAxis> axes = {{"a", {1, 2}}, {"b", {10, 20, 30}}};
  EXPECT_EQ(pointValues(axes, 4), (std::vector<double>{2, 20}));
}

// The warm step keeps the neighbour's grid and refines it by the new car's criterion; the cold
// solve of the same car starts from the uniform grid. Both must give the lap time within 0.01%.
TEST(ContinueLto, NeighboursOfTheDefaultCarMatchTheirColdSolvesWithin0p01Percent) {
  LtoOptions options;
  options.nodes = defaultLtoNodes(test::fsgTrack(), options.scheme);
  options.sensitivities = false;
  LtoSolutionPoint from;
  const LtoResult nominal = solveLto(test::fsgTrack(), defaultVehicle(), options, {}, &from);
  ASSERT_TRUE(nominal.solved());
  struct Step {
    const char* what;
    void (*apply)(VehicleParams&);
  };
  const Step steps[] = {{"mass 210 kg", [](VehicleParams& v) { v.mass = 210; }},
                        {"D -5%", [](VehicleParams& v) {
                           v.tire_front.D *= 0.95;
                           v.tire_rear.D *= 0.95;
                         }}};
  for (const Step& step : steps) {
    VehicleParams car = defaultVehicle();
    step.apply(car);
    LtoSolutionPoint next;
    const LtoResult warm = continueLto(test::fsgTrack(), car, options, from, {}, &next);
    const LtoResult cold = solveLto(test::fsgTrack(), car, options);
    ASSERT_TRUE(warm.solved() && cold.solved()) << step.what;
    EXPECT_LT(std::abs(warm.lap_time_s - cold.lap_time_s) / cold.lap_time_s, 1e-4) << step.what;
    EXPECT_LT(warm.iterations, cold.iterations) << step.what << ": the warm start saves iterations";
    // The neighbour's grid, with at most the intervals this car adds.
    EXPECT_GE(next.grid.intervalCount(), from.grid.intervalCount()) << step.what;
  }
}

}  // namespace
}  // namespace pitwall
