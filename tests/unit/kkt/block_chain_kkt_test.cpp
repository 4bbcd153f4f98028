// The block-chain KKT solver on systems laid out as Ipopt lays out the LTO's (lto_kkt_layout.hpp),
// checked against Eigen's dense solve and eigenvalues of the same matrix.
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "solver/kkt/block_chain_kkt.hpp"
#include "solver/kkt/lto_kkt_layout.hpp"
#include "tests/unit/kkt/random_lto_kkt.hpp"

namespace pitwall {
namespace {

using test::Kkt;
using test::randomLtoKkt;
using test::smallLtoShape;
using test::Twist;

void expectMatchesDense(const LtoKktShape& s, double delta_c, unsigned seed, Twist twist = {}) {
  std::mt19937 rng(seed);
  const Kkt k = randomLtoKkt(s, delta_c, rng, twist);
  auto layout = ltoKktLayout(s, s.kktDimension());
  ASSERT_TRUE(layout.has_value());
  BlockChainKkt solver(std::move(*layout), static_cast<int>(k.values.size()), k.rows.data(),
                       k.cols.data(), true);
  ASSERT_TRUE(solver.factor(k.values.data()));

  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(k.dense).eigenvalues();
  int negative = 0;
  for (int i = 0; i < ev.size(); ++i) negative += ev(i) < 0.0 ? 1 : 0;
  EXPECT_EQ(solver.inertia().negative, negative);
  EXPECT_EQ(solver.inertia().positive, s.kktDimension() - negative);

  const Eigen::VectorXd b = Eigen::VectorXd::Random(s.kktDimension());
  Eigen::VectorXd x = b;
  solver.solve(x.data());
  const Eigen::VectorXd reference = k.dense.fullPivLu().solve(b);
  EXPECT_LT((k.dense * x - b).norm(), 1e-9 * (k.dense.norm() * x.norm()));
  EXPECT_LT((x - reference).norm(), 1e-7 * reference.norm());
}

TEST(BlockChainKkt, HermiteSimpsonLayoutMatchesTheDenseSolveAndInertia) {
  expectMatchesDense(smallLtoShape(7, 2), 0.0, 1);
  expectMatchesDense(smallLtoShape(12, 2), 1e-6, 2);
}

TEST(BlockChainKkt, EulerLayoutMatchesTheDenseSolveAndInertia) {
  expectMatchesDense(smallLtoShape(9, 1), 0.0, 3);
  expectMatchesDense(smallLtoShape(2, 1), 1e-8, 4);
}

TEST(BlockChainKkt, TinySlackCurvatureLosesNoAccuracy) {
  // Late in a solve a slack far from its bound has Sigma_s = mu / s^2 of 1e-12 or less.
  for (double scale : {1e-8, 1e-12, 1e-15}) {
    SCOPED_TRACE(scale);
    Twist twist;
    twist.slack_scale = scale;
    expectMatchesDense(smallLtoShape(8, 2), 0.0, 21, twist);
  }
}

TEST(BlockChainKkt, LastIntervalWithoutCurvatureStillFactorises) {
  // The last interval's front meets its own defect rows: a flat direction there is held by
  // the constraints, not singular.
  Twist twist;
  twist.flat_last_var = true;
  expectMatchesDense(smallLtoShape(6, 2), 0.0, 23, twist);
  expectMatchesDense(smallLtoShape(6, 1), 0.0, 24, twist);
}

TEST(BlockChainKkt, ReportsDependentDefectRows) {
  // Row 1 of interval 1 is 0.3 x row 0: with delta_c = 0 the matrix is singular, which Ipopt
  // must hear (to regularise) rather than get a step of size 1e30.
  for (unsigned seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE(seed);
    const LtoKktShape s = smallLtoShape(5, 2);
    std::mt19937 rng(seed);
    Twist twist;
    twist.copied_row = 1;
    const Kkt k = randomLtoKkt(s, 0.0, rng, twist);
    BlockChainKkt solver(*ltoKktLayout(s, s.kktDimension()), static_cast<int>(k.values.size()),
                         k.rows.data(), k.cols.data(), true);
    EXPECT_FALSE(solver.factor(k.values.data()));
  }
}

TEST(BlockChainKkt, FactorAndSolveAllocateNothing) {
  const LtoKktShape s = smallLtoShape(30, 2);
  std::mt19937 rng(7);
  const Kkt k = randomLtoKkt(s, 0.0, rng);
  BlockChainKkt solver(*ltoKktLayout(s, s.kktDimension()), static_cast<int>(k.values.size()),
                       k.rows.data(), k.cols.data(), true);
  EXPECT_EQ(test::factorAndSolveAllocations(solver, k), 0);
}

TEST(BlockChainKkt, ReportsASingularSystem) {
  const LtoKktShape s = smallLtoShape(6, 2);
  std::mt19937 rng(9);
  Kkt k = randomLtoKkt(s, 0.0, rng);
  // Zero every entry of one defect row: its multiplier is then free.
  const int row = s.variables() + s.inequalities() + 5 + 1;
  for (std::size_t e = 0; e < k.values.size(); ++e) {
    if (k.rows[e] == row || k.cols[e] == row) k.values[e] = 0.0;
  }
  BlockChainKkt solver(*ltoKktLayout(s, s.kktDimension()), static_cast<int>(k.values.size()),
                       k.rows.data(), k.cols.data(), true);
  EXPECT_FALSE(solver.factor(k.values.data()));
}

TEST(BlockChainKkt, RejectsAPatternThatIsNotAChain) {
  const LtoKktShape s = smallLtoShape(8, 2);
  std::mt19937 rng(13);
  Kkt k = randomLtoKkt(s, 0.0, rng);
  // Couple the first interval's defect row to a point four intervals away.
  const int row = s.variables() + s.inequalities() + 1;
  k.rows.push_back(row);
  k.cols.push_back(4 * 2 * s.variables_per_point + 1);
  k.values.push_back(1.0);
  try {
    BlockChainKkt solver(*ltoKktLayout(s, s.kktDimension()), static_cast<int>(k.values.size()),
                         k.rows.data(), k.cols.data(), true);
    FAIL() << "accepted an entry outside the chain";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not neighbours"), std::string::npos) << e.what();
  }
}

// The sensitivities' adjoint factorises its own triplets of K with the analysis of Ipopt's
// pattern (BlockChainKkt::mapPattern): the same matrix in another order and split, through the
// mapped pattern, must give the fresh analysis' solution and inertia, bit for bit.
TEST(BlockChainKkt, AnotherPatternOfTheSameSystemReusesTheAnalysis) {
  const LtoKktShape s = smallLtoShape(9, 2);
  std::mt19937 rng(21);
  const Kkt k = randomLtoKkt(s, 1e-7, rng);
  BlockChainKkt analysed(*ltoKktLayout(s, s.kktDimension()), static_cast<int>(k.values.size()),
                         k.rows.data(), k.cols.data(), true);
  // The same entries, 0-based, in reverse order, every (r, c) written as (c, r), the first
  // entry split once more.
  std::vector<int> rows, cols;
  std::vector<double> values;
  for (std::size_t e = k.values.size(); e-- > 0;) {
    rows.push_back(k.cols[e] - 1);
    cols.push_back(k.rows[e] - 1);
    values.push_back(k.values[e]);
  }
  rows.push_back(rows.front());
  cols.push_back(cols.front());
  values.push_back(0.5 * values.front());
  values.front() *= 0.5;
  const auto map =
      analysed.mapPattern(static_cast<int>(values.size()), rows.data(), cols.data(), false);
  ASSERT_TRUE(map.has_value());
  EXPECT_EQ(map->nonzeros(), static_cast<int>(values.size()));
  BlockChainKkt fresh(*ltoKktLayout(s, s.kktDimension()), static_cast<int>(values.size()),
                      rows.data(), cols.data(), false);
  ASSERT_TRUE(fresh.factor(values.data()));
  // A different matrix first, so nothing of it may stay in the storage.
  std::vector<double> other = k.values;
  for (double& v : other) v *= -2.0;
  analysed.factor(other.data());
  ASSERT_TRUE(analysed.factor(*map, values.data()));
  EXPECT_EQ(analysed.inertia().negative, fresh.inertia().negative);
  EXPECT_EQ(analysed.inertia().positive, fresh.inertia().positive);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(s.kktDimension());
  Eigen::VectorXd x = b;
  Eigen::VectorXd y = b;
  analysed.solve(x.data());
  fresh.solve(y.data());
  EXPECT_LT((k.dense * x - b).norm(), 1e-9 * (k.dense.norm() * x.norm()));
  EXPECT_LT((x - y).norm(), 1e-12 * y.norm());
}

TEST(BlockChainKkt, MapPatternRefusesWhatTheAnalysisDoesNotHold) {
  const LtoKktShape s = smallLtoShape(8, 2);
  std::mt19937 rng(23);
  const Kkt k = randomLtoKkt(s, 0.0, rng);
  const BlockChainKkt analysed(*ltoKktLayout(s, s.kktDimension()),
                               static_cast<int>(k.values.size()), k.rows.data(), k.cols.data(),
                               true);
  const int n = s.variables();
  const int md = s.inequalities();
  const int mc = s.equalities();
  auto mapped = [&](int r, int c) {
    std::vector<int> rows = k.rows;
    std::vector<int> cols = k.cols;
    rows.push_back(r + 1);
    cols.push_back(c + 1);
    return analysed.mapPattern(static_cast<int>(rows.size()), rows.data(), cols.data(), true)
        .has_value();
  };
  EXPECT_TRUE(mapped(0, 0));
  // Inequality 0's multiplier couples to point 0 only: to a variable of point 1 is new.
  EXPECT_FALSE(mapped(n + md + mc, s.variables_per_point));
  // A defect row of interval 0 and a point four intervals away: no front holds both.
  EXPECT_FALSE(mapped(n + md + 1, 4 * 2 * s.variables_per_point + 1));
  // A slack (a pair's leaf) coupled to anything but its multiplier.
  EXPECT_FALSE(mapped(n, 0));
  EXPECT_FALSE(mapped(s.kktDimension(), 0));
}

TEST(BlockChainKkt, RejectsAnEntryOutsideTheDimension) {
  const LtoKktShape s = smallLtoShape(4, 1);
  const std::vector<int> rows = {1, s.kktDimension() + 1};
  const std::vector<int> cols = {1, 1};
  EXPECT_THROW(BlockChainKkt(*ltoKktLayout(s, s.kktDimension()), 2, rows.data(), cols.data(), true),
               std::invalid_argument);
}

// The closing rows meet node 0 through the relay (lto_kkt_layout.hpp): fronts carry the relays,
// not the rows; a relay with an index outside the system, a row that is also a source, or copies
// that no front eliminates is refused.
TEST(BlockChainKkt, FrontsCarryTheRelaysInsteadOfTheClosingRows) {
  const LtoKktShape s = smallLtoShape(6, 2);
  const auto layout = ltoKktLayout(s, s.kktDimension());
  ASSERT_TRUE(layout.has_value());
  EXPECT_EQ(layout->relay.source.size(), static_cast<std::size_t>(s.variables_per_point));
  EXPECT_EQ(layout->relay.rows.size(), static_cast<std::size_t>(s.defect_rows_per_interval));
  for (std::size_t f = 0; f + 1 < layout->fronts.size(); ++f) {
    EXPECT_EQ(layout->fronts[f].trailing.size(),
              static_cast<std::size_t>(2 * s.variables_per_point));
  }
}

TEST(BlockChainKkt, RejectsABrokenRelay) {
  const LtoKktShape s = smallLtoShape(6, 2);
  std::mt19937 rng(17);
  const Kkt k = randomLtoKkt(s, 0.0, rng);
  auto build = [&](const BlockChainLayout& layout) {
    BlockChainKkt solver(layout, static_cast<int>(k.values.size()), k.rows.data(), k.cols.data(),
                         true);
  };
  BlockChainLayout outside = *ltoKktLayout(s, s.kktDimension());
  outside.relay.source[0] = s.kktDimension();
  EXPECT_THROW(build(outside), std::invalid_argument);
  BlockChainLayout row_is_source = *ltoKktLayout(s, s.kktDimension());
  row_is_source.relay.rows[0] = row_is_source.relay.source[1];
  EXPECT_THROW(build(row_is_source), std::invalid_argument);
  // The last front without the copies: a relay cannot meet its copy.
  BlockChainLayout no_copy = *ltoKktLayout(s, s.kktDimension());
  auto& last = no_copy.fronts.back().own;
  last.erase(last.end() - 2 * s.variables_per_point, last.end() - s.variables_per_point);
  EXPECT_THROW(build(no_copy), std::invalid_argument);
}

TEST(LtoKktLayout, TakesOnlyTheNlpsOwnSystem) {
  const LtoKktShape s = smallLtoShape(10, 2);
  EXPECT_TRUE(ltoKktLayout(s, s.kktDimension()).has_value());
  // A system with two more variables per constraint row (as an uncondensed restoration
  // phase would have) is not the LTO's.
  const int resto = s.kktDimension() + 2 * (s.equalities() + s.inequalities());
  EXPECT_FALSE(ltoKktLayout(s, resto).has_value());
}

}  // namespace
}  // namespace pitwall
