#include "clients/car/state_csv.hpp"

#include <gtest/gtest.h>

namespace pitwall::car {
namespace {

TEST(CarStateCsv, NdjsonAndRandomTextAreNotAHeader) {
  EXPECT_FALSE(StateCsv::fromHeader(R"({"t":0,"x":0})").has_value());
  EXPECT_FALSE(StateCsv::fromHeader("hello,world").has_value());
  EXPECT_FALSE(StateCsv::fromHeader("").has_value());
}

TEST(CarStateCsv, ReadsColumnsByName) {
  const auto csv = StateCsv::fromHeader("time,s,n,mu,vx,vy,r,delta,T,x,y,psi,solve_ms\r");
  ASSERT_TRUE(csv.has_value());
  EXPECT_TRUE(csv->missingColumns().empty());
  EXPECT_FALSE(csv->derivesPsi());
  const StateMessage m = csv->parse("0.05, 3, 0.1, 0.02, 12, 0.3, 0.4, 0.05, 0.6, 7, 8, 1.5, 0.3");
  ASSERT_TRUE(m.ok) << m.error;
  EXPECT_DOUBLE_EQ(m.state.time, 0.05);
  EXPECT_DOUBLE_EQ(m.state.x, 7.0);
  EXPECT_DOUBLE_EQ(m.state.y, 8.0);
  EXPECT_DOUBLE_EQ(m.state.psi, 1.5);
  EXPECT_DOUBLE_EQ(m.state.vx, 12.0);
  EXPECT_DOUBLE_EQ(m.state.vy, 0.3);
  EXPECT_DOUBLE_EQ(m.state.r, 0.4);
  EXPECT_DOUBLE_EQ(m.state.delta, 0.05);
  EXPECT_DOUBLE_EQ(m.state.T, 0.6);
}

TEST(CarStateCsv, DerivesPsiFromSAndMu) {
  auto csv = StateCsv::fromHeader("t;s;mu;vx;vy;r;delta;T;x;y");
  ASSERT_TRUE(csv.has_value());
  EXPECT_TRUE(csv->derivesPsi());
  EXPECT_TRUE(csv->missingColumns().empty());
  EXPECT_FALSE(csv->parse("0;10;0.1;5;0;0;0;0;1;2").ok);  // no path yet
  csv->setHeadingAt([](double s) { return 0.01 * s; });
  const StateMessage m = csv->parse("0;10;0.1;5;0;0;0;0;1;2");
  ASSERT_TRUE(m.ok) << m.error;
  EXPECT_DOUBLE_EQ(m.state.psi, 0.2);
}

TEST(CarStateCsv, ReportsMissingColumns) {
  const auto csv = StateCsv::fromHeader("time,x,y,vx");
  ASSERT_TRUE(csv.has_value());
  EXPECT_EQ(csv->missingColumns(), (std::vector<std::string>{"psi", "vy", "r", "delta", "T"}));
}

TEST(CarStateCsv, BadCellsAreNamed) {
  const auto csv = StateCsv::fromHeader("time,x,y,psi,vx,vy,r,delta,T");
  ASSERT_TRUE(csv.has_value());
  StateMessage m = csv->parse("0.1,1,2,0,abc,0,0,0,0");
  EXPECT_FALSE(m.ok);
  EXPECT_EQ(m.field, "vx");
  EXPECT_TRUE(m.has_time);
  m = csv->parse("0.1,1,2,0,5,0,0,0");  // short row
  EXPECT_FALSE(m.ok);
  EXPECT_EQ(m.field, "T");
  m = csv->parse("0.1,1,2,0,5,nan,0,0,0");
  EXPECT_FALSE(m.ok);
  EXPECT_EQ(m.field, "vy");
  m = csv->parse("0.1,1,2,0,5,0,0,,0");
  EXPECT_FALSE(m.ok);
  EXPECT_EQ(m.field, "delta");
  m = csv->parse("");
  EXPECT_FALSE(m.ok);
  m = csv->parse("x,1,2,0,5,0,0,0,0");
  EXPECT_FALSE(m.ok);
  EXPECT_EQ(m.field, "t");
  EXPECT_FALSE(m.has_time);
}

}  // namespace
}  // namespace pitwall::car

namespace pitwall::car {
namespace {

TEST(CarStateCsv, ReadsTheSimulatorLogHeader) {
  auto csv = StateCsv::fromHeader(
      "time_s,s_m,n_m,mu_rad,vx_mps,vy_mps,r_radps,delta_rad,T,steer_rate_radps,"
      "throttle_rate_ps,solve_time_ms,qp_iterations,max_slack,x_m,y_m");
  ASSERT_TRUE(csv.has_value());
  EXPECT_TRUE(csv->missingColumns().empty());
  EXPECT_TRUE(csv->derivesPsi());
  csv->setHeadingAt([](double) { return 1.0; });
  const StateMessage m = csv->parse("0.5,12,0.1,0.05,8,0.2,0.3,0.04,0.5,0,0,0.4,10,0,3,4");
  ASSERT_TRUE(m.ok) << m.error;
  EXPECT_DOUBLE_EQ(m.state.time, 0.5);
  EXPECT_DOUBLE_EQ(m.state.psi, 1.05);
  EXPECT_DOUBLE_EQ(m.state.x, 3.0);
  EXPECT_DOUBLE_EQ(m.state.y, 4.0);
  EXPECT_DOUBLE_EQ(m.state.vx, 8.0);
  EXPECT_DOUBLE_EQ(m.state.T, 0.5);
}

}  // namespace
}  // namespace pitwall::car
