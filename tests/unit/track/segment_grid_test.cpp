#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "solver/track/closed_polyline.hpp"
#include "solver/track/loop_crossing.hpp"
#include "solver/track/segment_grid.hpp"

namespace pitwall {
namespace {

Loop wobblyCircle(std::size_t n, double radius, std::mt19937& rng) {
  std::uniform_real_distribution<double> wobble(-0.2, 0.2);
  Loop loop;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(n);
    loop.emplace_back((radius + wobble(rng)) * std::cos(a), (radius + wobble(rng)) * std::sin(a));
  }
  return loop;
}

void expectSameAsBruteForce(const Loop& loop, const Eigen::Vector2d& p) {
  const SegmentGrid grid(loop);
  const PolylinePoint want = closestPoint(loop, p);
  const PolylinePoint got = grid.closest(p);
  EXPECT_EQ(got.segment, want.segment) << p.transpose();
  EXPECT_DOUBLE_EQ(got.distance, want.distance);
  EXPECT_DOUBLE_EQ(got.arc_length, want.arc_length);
}

TEST(SegmentGrid, ClosestMatchesBruteForceInsideAndFarOutside) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> where(-80.0, 80.0);
  for (const std::size_t n : {3u, 17u, 400u}) {
    const Loop loop = wobblyCircle(n, 50.0, rng);
    for (int k = 0; k < 300; ++k) expectSameAsBruteForce(loop, {where(rng), where(rng)});
    expectSameAsBruteForce(loop, {1e5, -3e4});
    expectSameAsBruteForce(loop, {0.0, 0.0});
  }
}

TEST(SegmentGrid, FewFarPointsNeedFewCells) {
  // Issue 14 #2: nine points 3 µm apart, (50, 50), then (0, 3e-6). The old grid took its cell
  // from the median spacing: 10^13 cells.
  Loop loop;
  for (int i = 0; i < 9; ++i) loop.emplace_back(3e-6 * i, 0.0);
  loop.emplace_back(50.0, 50.0);
  loop.emplace_back(0.0, 3e-6);
  const SegmentGrid grid(loop, 6e-6);
  EXPECT_LE(grid.cellCount(), 5 * loop.size() + 1);
  expectSameAsBruteForce(loop, {25.0, 20.0});
  EXPECT_FALSE(findSelfCrossing(loop));
}

TEST(SegmentGrid, CrossingFoundAcrossLongSegments) {
  // A bow tie drawn with long diagonals and many short points elsewhere.
  Loop loop;
  for (int i = 0; i <= 100; ++i) loop.emplace_back(0.1 * i, 0.0);
  loop.emplace_back(0.0, 10.0);
  loop.emplace_back(10.0, 10.0);
  const auto crossing = findSelfCrossing(loop);
  ASSERT_TRUE(crossing);
  EXPECT_NEAR(crossing->position.x(), 5.0, 1e-9);
  EXPECT_NEAR(crossing->position.y(), 5.0, 1e-9);
}

}  // namespace
}  // namespace pitwall
