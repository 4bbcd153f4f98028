#include "clients/car/stale_guard.hpp"

#include <gtest/gtest.h>

namespace pitwall::car {
namespace {

TEST(CarStaleGuard, FirstMessageIsFresh) {
  StaleGuard g(0.1);
  EXPECT_FALSE(g.newest().has_value());
  EXPECT_EQ(g.check(123.0), Staleness::Fresh);
  EXPECT_DOUBLE_EQ(*g.newest(), 123.0);
}

TEST(CarStaleGuard, RegularStreamIsFresh) {
  StaleGuard g(0.1);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(g.check(0.025 * i), Staleness::Fresh) << i;
}

TEST(CarStaleGuard, OlderOrRepeatedTimeIsOutOfOrder) {
  StaleGuard g(0.1);
  g.check(1.0);
  double gap = 0.0;
  EXPECT_EQ(g.check(0.975, gap), Staleness::OutOfOrder);
  EXPECT_NEAR(gap, -0.025, 1e-12);
  EXPECT_EQ(g.check(1.0), Staleness::OutOfOrder);  // a repeat is not newer
  EXPECT_DOUBLE_EQ(*g.newest(), 1.0);              // the mark did not move back
  EXPECT_EQ(g.check(1.025), Staleness::Fresh);
}

TEST(CarStaleGuard, LateOldPacketsCannotDragTheMarkBack) {
  StaleGuard g(0.1);
  g.check(2.0);
  EXPECT_EQ(g.check(0.5), Staleness::OutOfOrder);
  EXPECT_EQ(g.check(0.525), Staleness::OutOfOrder);  // would be "fresh" against 0.5
  EXPECT_EQ(g.check(2.025), Staleness::Fresh);
}

TEST(CarStaleGuard, GapBeyondTheLimitIsStaleThenTheStreamResumes) {
  StaleGuard g(0.1);
  g.check(1.0);
  double gap = 0.0;
  EXPECT_EQ(g.check(1.2, gap), Staleness::Gap);
  EXPECT_NEAR(gap, 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(*g.newest(), 1.2);  // a gap message is new: the mark moves
  EXPECT_EQ(g.check(1.225), Staleness::Fresh);
}

TEST(CarStaleGuard, GapOfExactlyTheLimitPasses) {
  StaleGuard g(0.1);
  g.check(0.2);
  EXPECT_EQ(g.check(0.3), Staleness::Fresh);  // 0.3 - 0.2 is 0.09999999999999998 or 0.1
  EXPECT_EQ(g.check(0.4), Staleness::Fresh);
  EXPECT_EQ(g.check(0.5000001), Staleness::Gap);  // 100.0001 ms
}

TEST(CarStaleGuard, Names) {
  EXPECT_STREQ(toString(Staleness::Fresh), "fresh");
  EXPECT_STREQ(toString(Staleness::OutOfOrder), "out_of_order");
  EXPECT_STREQ(toString(Staleness::Gap), "gap");
}

}  // namespace
}  // namespace pitwall::car
