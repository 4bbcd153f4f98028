// The bordered block-chain solver (bordered_kkt.hpp) on random chains with a dense border row,
// checked against Eigen's dense solve and eigenvalues of the whole matrix: a border whose Schur
// complement is positive, negative or zero (a singular system), and an energy budget's slack and
// multiplier laid out as Ipopt lays out the LTO's (lto_kkt_layout.hpp).
#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "solver/kkt/block_chain_kkt.hpp"
#include "solver/kkt/bordered_kkt.hpp"
#include "solver/kkt/lto_kkt_layout.hpp"
#include "tests/unit/kkt/random_lto_kkt.hpp"

namespace pitwall {
namespace {

using test::Kkt;
using test::randomLtoKkt;
using test::smallLtoShape;

int negativeEigenvalues(const Eigen::MatrixXd& m) {
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues();
  int negative = 0;
  for (int i = 0; i < ev.size(); ++i) negative += ev(i) < 0.0 ? 1 : 0;
  return negative;
}

// A chain of `shape` with one border index inserted at `at` (the chain's indices from `at` on
// move up by one): its row over the chain is `column`, its diagonal `diagonal`.
struct BorderedSystem {
  BorderedLayout layout;
  Kkt k;  // triplets 1-based, as Ipopt gives them
};

BorderedSystem withBorder(const LtoKktShape& s, const Kkt& chain, int at,
                          const Eigen::VectorXd& column, double diagonal) {
  const int n = s.kktDimension();
  auto moved = [at](int i) { return i < at ? i : i + 1; };
  BorderedSystem out;
  out.layout.dimension = n + 1;
  out.layout.border = {at};
  out.layout.chain = *ltoKktLayout(s, n);
  Kkt& k = out.k;
  for (std::size_t e = 0; e < chain.values.size(); ++e) {
    k.rows.push_back(moved(chain.rows[e] - 1) + 1);
    k.cols.push_back(moved(chain.cols[e] - 1) + 1);
    k.values.push_back(chain.values[e]);
  }
  k.dense = Eigen::MatrixXd::Zero(n + 1, n + 1);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) k.dense(moved(i), moved(j)) = chain.dense(i, j);
  }
  for (int i = 0; i < n; ++i) {
    if (column(i) == 0.0) continue;
    // Both triangles, as Ipopt's Jacobian and its transpose might come.
    if (i % 2 == 0) {
      k.rows.push_back(at + 1);
      k.cols.push_back(moved(i) + 1);
    } else {
      k.rows.push_back(moved(i) + 1);
      k.cols.push_back(at + 1);
    }
    k.values.push_back(column(i));
    k.dense(at, moved(i)) = k.dense(moved(i), at) = column(i);
  }
  k.rows.push_back(at + 1);
  k.cols.push_back(at + 1);
  k.values.push_back(diagonal);
  k.dense(at, at) = diagonal;
  return out;
}

void expectSolvesAsDense(BorderedKkt& solver, const Eigen::MatrixXd& dense) {
  const int negative = negativeEigenvalues(dense);
  EXPECT_EQ(solver.inertia().negative, negative);
  EXPECT_EQ(solver.inertia().positive, dense.rows() - negative);
  EXPECT_EQ(solver.inertia().zero, 0);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(dense.rows());
  Eigen::VectorXd x = b;
  solver.solve(x.data());
  const Eigen::VectorXd reference = dense.fullPivLu().solve(b);
  EXPECT_LT((dense * x - b).norm(), 1e-9 * (dense.norm() * x.norm()));
  EXPECT_LT((x - reference).norm(), 1e-7 * reference.norm());
}

// s = P - c^T K^-1 c of the dense copy set to `sign` times a size of its terms.
void expectBorderOfSign(const LtoKktShape& s, unsigned seed, int at, double sign) {
  std::mt19937 rng(seed);
  const Kkt chain = randomLtoKkt(s, 1e-8, rng);
  std::normal_distribution<double> g;
  Eigen::VectorXd column(s.kktDimension());
  for (int i = 0; i < column.size(); ++i) column(i) = g(rng);
  const double q = column.dot(chain.dense.fullPivLu().solve(column));
  const double schur = sign * (1.0 + std::fabs(q));
  BorderedSystem sys = withBorder(s, chain, at, column, q + schur);
  BorderedKkt solver(sys.layout, static_cast<int>(sys.k.values.size()), sys.k.rows.data(),
                     sys.k.cols.data(), true);
  ASSERT_TRUE(solver.factor(sys.k.values.data()));
  expectSolvesAsDense(solver, sys.k.dense);
  // Haynsworth: the border adds its sign to the chain's inertia.
  const int chain_negative = negativeEigenvalues(chain.dense);
  EXPECT_EQ(solver.inertia().negative, chain_negative + (sign < 0.0 ? 1 : 0));
}

TEST(BorderedKkt, ADenseBorderRowMatchesTheDenseSolveAndInertia) {
  for (const double sign : {1.0, -1.0}) {
    SCOPED_TRACE(sign);
    // The border in the middle of the chain's indices, first and last.
    expectBorderOfSign(smallLtoShape(7, 2), 1, 40, sign);
    expectBorderOfSign(smallLtoShape(5, 1), 2, 0, sign);
    const LtoKktShape s = smallLtoShape(6, 2);
    expectBorderOfSign(s, 3, s.kktDimension(), sign);
  }
}

TEST(BorderedKkt, ABorderThatMakesTheSystemSingularIsReported) {
  // c = K v and P = v^T K v: M [v; -1] = 0, so s = P - c^T K^-1 c is zero but for roundoff.
  const LtoKktShape s = smallLtoShape(6, 2);
  for (unsigned seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(seed);
    std::mt19937 rng(seed);
    const Kkt chain = randomLtoKkt(s, 0.0, rng);
    // The chain itself is regular: what is singular is the border.
    BlockChainKkt alone(*ltoKktLayout(s, s.kktDimension()), static_cast<int>(chain.values.size()),
                        chain.rows.data(), chain.cols.data(), true);
    ASSERT_TRUE(alone.factor(chain.values.data()));
    std::normal_distribution<double> g;
    Eigen::VectorXd v(s.kktDimension());
    for (int i = 0; i < v.size(); ++i) v(i) = g(rng);
    const Eigen::VectorXd column = chain.dense * v;
    BorderedSystem sys = withBorder(s, chain, 17, column, v.dot(column));
    // The test's own premise: the dense matrix is singular to working precision.
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(sys.k.dense).singularValues();
    ASSERT_LT(sv(sv.size() - 1), 1e-12 * sv(0));
    BorderedKkt solver(sys.layout, static_cast<int>(sys.k.values.size()), sys.k.rows.data(),
                       sys.k.cols.data(), true);
    EXPECT_FALSE(solver.factor(sys.k.values.data()));
  }
  // A border row that is zero altogether.
  std::mt19937 rng(5);
  const Kkt chain = randomLtoKkt(s, 0.0, rng);
  BorderedSystem zero = withBorder(s, chain, 3, Eigen::VectorXd::Zero(s.kktDimension()), 0.0);
  BorderedKkt solver(zero.layout, static_cast<int>(zero.k.values.size()), zero.k.rows.data(),
                     zero.k.cols.data(), true);
  EXPECT_FALSE(solver.factor(zero.k.values.data()));
}

// An energy budget: a lap inequality whose multiplier meets every point, with its slack, laid out
// as Ipopt's [x, s, y_c, y_d]; late in a solve the slack's Sigma is tiny.
TEST(BorderedKkt, AnEnergyBudgetsRowAsTheBorderMatchesTheDenseSolve) {
  unsigned seed = 30;
  for (const int points_per_interval : {2, 1}) {
    for (const double slack_scale : {1.0, 1e-12}) {
      for (const double delta_c : {0.0, 1e-8}) {
        SCOPED_TRACE(std::to_string(points_per_interval) + " points, slack scale " +
                     std::to_string(slack_scale) + ", delta_c " + std::to_string(delta_c));
        LtoKktShape s = smallLtoShape(8, points_per_interval);
        s.lap_inequalities = 1;
        std::mt19937 rng(++seed);
        test::Twist twist;
        twist.slack_scale = slack_scale;
        const Kkt k = randomLtoKkt(s, delta_c, rng, twist);
        std::optional<BorderedLayout> layout = ltoBorderedKktLayout(s, s.kktDimension());
        ASSERT_TRUE(layout.has_value());
        ASSERT_EQ(layout->border.size(), 2u);
        BorderedKkt solver(std::move(*layout), static_cast<int>(k.values.size()), k.rows.data(),
                           k.cols.data(), true);
        ASSERT_TRUE(solver.factor(k.values.data()));
        expectSolvesAsDense(solver, k.dense);
      }
    }
  }
}

TEST(BorderedKkt, WithoutABorderItIsTheChain) {
  const LtoKktShape s = smallLtoShape(9, 2);
  std::mt19937 rng(41);
  const Kkt k = randomLtoKkt(s, 1e-7, rng);
  std::optional<BorderedLayout> layout = ltoBorderedKktLayout(s, s.kktDimension());
  ASSERT_TRUE(layout.has_value());
  EXPECT_TRUE(layout->border.empty());
  const int nz = static_cast<int>(k.values.size());
  BorderedKkt bordered(std::move(*layout), nz, k.rows.data(), k.cols.data(), true);
  BlockChainKkt chain(*ltoKktLayout(s, s.kktDimension()), nz, k.rows.data(), k.cols.data(), true);
  ASSERT_TRUE(bordered.factor(k.values.data()));
  ASSERT_TRUE(chain.factor(k.values.data()));
  EXPECT_EQ(bordered.inertia().negative, chain.inertia().negative);
  EXPECT_EQ(bordered.inertia().positive, chain.inertia().positive);
  const Eigen::VectorXd b = Eigen::VectorXd::Random(s.kktDimension());
  Eigen::VectorXd x = b;
  Eigen::VectorXd y = b;
  bordered.solve(x.data());
  chain.solve(y.data());
  EXPECT_EQ((x - y).norm(), 0.0);
  EXPECT_TRUE(bordered.releaseChain() != nullptr);
}

// A random system of `intervals` two-point intervals with one lap inequality (the chain's
// border), and the bordered solver of its layout.
struct LapRowSystem {
  Kkt k;
  BorderedKkt solver;
};

LapRowSystem lapRowSystem(int intervals, unsigned seed) {
  LtoKktShape s = smallLtoShape(intervals, 2);
  s.lap_inequalities = 1;
  std::mt19937 rng(seed);
  Kkt k = randomLtoKkt(s, 0.0, rng);
  BorderedKkt solver(*ltoBorderedKktLayout(s, s.kktDimension()), static_cast<int>(k.values.size()),
                     k.rows.data(), k.cols.data(), true);
  return {std::move(k), std::move(solver)};
}

TEST(BorderedKkt, ABorderedSolverHandsNoChainOver) {
  LapRowSystem sys = lapRowSystem(6, 43);
  EXPECT_TRUE(sys.solver.releaseChain() == nullptr);
}

TEST(BorderedKkt, FactorAndSolveAllocateNothing) {
  LapRowSystem sys = lapRowSystem(30, 47);
  EXPECT_EQ(test::factorAndSolveAllocations(sys.solver, sys.k), 0);
}

TEST(BorderedKkt, RefusesABorderItCannotHold) {
  const LtoKktShape s = smallLtoShape(5, 2);
  std::mt19937 rng(53);
  const Kkt chain = randomLtoKkt(s, 0.0, rng);
  const BorderedSystem sys = withBorder(s, chain, 4, Eigen::VectorXd::Ones(s.kktDimension()), 1.0);
  auto refusal = [&](const BorderedLayout& layout) -> std::string {
    try {
      BorderedKkt solver(layout, static_cast<int>(sys.k.values.size()), sys.k.rows.data(),
                         sys.k.cols.data(), true);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  BorderedLayout outside = sys.layout;
  outside.border = {sys.layout.dimension};
  EXPECT_NE(refusal(outside).find("border index"), std::string::npos) << refusal(outside);
  BorderedLayout repeated = sys.layout;
  repeated.border = {4, 4};
  repeated.dimension += 1;  // so that the chain's dimension fits two border indices
  EXPECT_NE(refusal(repeated).find("repeated"), std::string::npos) << refusal(repeated);
  BorderedLayout no_border = sys.layout;
  no_border.border.clear();
  EXPECT_NE(refusal(no_border).find("needs a chain of dimension"), std::string::npos)
      << refusal(no_border);
}

TEST(LtoKktLayout, ALapInequalityIsTheBorderAroundTheChainWithoutIt) {
  LtoKktShape s = smallLtoShape(10, 2);
  s.lap_inequalities = 1;
  // The chain's own layout does not take a shape with a lap row; the bordered one takes only
  // its dimension.
  EXPECT_FALSE(ltoKktLayout(s, s.kktDimension()).has_value());
  EXPECT_FALSE(ltoBorderedKktLayout(s, s.kktDimension() - 2).has_value());
  const std::optional<BorderedLayout> layout = ltoBorderedKktLayout(s, s.kktDimension());
  ASSERT_TRUE(layout.has_value());
  const int n = s.variables();
  const int md = s.inequalities();
  // The slack after the points' slacks; the multiplier last of all.
  EXPECT_EQ(layout->border, (std::vector<int>{n + md, s.kktDimension() - 1}));
  LtoKktShape free_shape = s;
  free_shape.lap_inequalities = 0;
  EXPECT_EQ(layout->chain.dimension, free_shape.kktDimension());
}

}  // namespace
}  // namespace pitwall
