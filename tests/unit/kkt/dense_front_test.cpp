// The dense Bunch-Kaufman front against Eigen's dense algebra: solutions, inertia from
// eigenvalues, and the Schur complement a partial factorisation leaves behind.
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "solver/kkt/dense_front.hpp"

namespace pitwall {
namespace {

struct Front {
  explicit Front(const Eigen::MatrixXd& m, int pivots)
      : a(m),
        swap(static_cast<std::size_t>(pivots)),
        kind(static_cast<std::size_t>(pivots)),
        scratch(3 * static_cast<std::size_t>(m.rows())) {
    v.a = a.data();
    v.size = static_cast<int>(m.rows());
    v.pivots = pivots;
    v.swap = swap.data();
    v.kind = kind.data();
    v.scratch = scratch.data();
  }
  Eigen::MatrixXd a;
  std::vector<int> swap;
  std::vector<int> kind;
  std::vector<double> scratch;
  FrontView v;
};

// [H A^T; A -delta I] with an indefinite H: the shape of an interior-point KKT block.
Eigen::MatrixXd saddlePoint(int nx, int ny, double delta, std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd h = Eigen::MatrixXd::NullaryExpr(nx, nx, [&] { return g(rng); });
  h = 0.5 * (h + h.transpose()).eval();
  const Eigen::MatrixXd a = Eigen::MatrixXd::NullaryExpr(ny, nx, [&] { return g(rng); });
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(nx + ny, nx + ny);
  k.topLeftCorner(nx, nx) = h;
  k.bottomLeftCorner(ny, nx) = a;
  k.topRightCorner(nx, ny) = a.transpose();
  k.bottomRightCorner(ny, ny) = -delta * Eigen::MatrixXd::Identity(ny, ny);
  return k;
}

Inertia eigenInertia(const Eigen::MatrixXd& m) {
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues();
  Inertia in;
  for (int i = 0; i < ev.size(); ++i) (ev(i) > 0.0 ? in.positive : in.negative) += 1;
  return in;
}

TEST(DenseFront, SolvesSaddlePointSystemsAndCountsTheirInertia) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const int nx = 3 + trial % 7;
    const int ny = 1 + trial % 4;
    const Eigen::MatrixXd k = saddlePoint(nx, ny, trial % 2 == 0 ? 0.0 : 1e-8, rng);
    Front f(k, nx + ny);
    Inertia in;
    ASSERT_TRUE(factorFront(f.v, in)) << "trial " << trial;
    const Inertia expected = eigenInertia(k);
    EXPECT_EQ(in.positive, expected.positive) << "trial " << trial;
    EXPECT_EQ(in.negative, expected.negative) << "trial " << trial;

    const Eigen::VectorXd b = Eigen::VectorXd::Random(nx + ny);
    Eigen::VectorXd x = b;
    forwardFront(f.v, x.data());
    backwardFront(f.v, x.data());
    EXPECT_LT((k * x - b).norm(), 1e-10 * (k.norm() * x.norm() + b.norm())) << "trial " << trial;
  }
}

TEST(DenseFront, ZeroDiagonalsTakeTwoByTwoPivots) {
  // A diagonal pivot is impossible here: every diagonal entry is zero.
  Eigen::MatrixXd k(4, 4);
  k << 0, 2, 0, 1,  //
      2, 0, 1, 0,   //
      0, 1, 0, 3,   //
      1, 0, 3, 0;
  Front f(k, 4);
  Inertia in;
  ASSERT_TRUE(factorFront(f.v, in));
  EXPECT_EQ(f.kind[0], 2);
  EXPECT_EQ(in.positive, 2);
  EXPECT_EQ(in.negative, 2);
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(4, 1.0, 4.0);
  const Eigen::VectorXd b = x;
  forwardFront(f.v, x.data());
  backwardFront(f.v, x.data());
  EXPECT_LT((k * x - b).norm(), 1e-12);
}

TEST(DenseFront, PartialFactorisationLeavesTheSchurComplement) {
  std::mt19937 rng(5);
  const int p = 9;
  const int r = 5;
  const Eigen::MatrixXd k = saddlePoint(8, 6, 0.0, rng);
  ASSERT_EQ(k.rows(), p + r);
  Front f(k, p);
  Inertia in;
  ASSERT_TRUE(factorFront(f.v, in));
  const Eigen::MatrixXd a = k.topLeftCorner(p, p);
  const Eigen::MatrixXd b = k.bottomLeftCorner(r, p);
  const Eigen::MatrixXd schur = k.bottomRightCorner(r, r) - b * a.fullPivLu().solve(b.transpose());
  const Eigen::MatrixXd trailing = f.a.bottomRightCorner(r, r);
  for (int i = 0; i < r; ++i) {
    for (int j = 0; j <= i; ++j) {
      EXPECT_NEAR(trailing(i, j), schur(i, j), 1e-10 * schur.norm()) << i << "," << j;
    }
  }
  const Inertia leading = eigenInertia(a);
  EXPECT_EQ(in.positive, leading.positive);
  EXPECT_EQ(in.negative, leading.negative);

  // Forward, the Schur system solved densely, backward: the full system's solution.
  const Eigen::VectorXd rhs = Eigen::VectorXd::Random(p + r);
  Eigen::VectorXd x = rhs;
  forwardFront(f.v, x.data());
  x.tail(r) = schur.fullPivLu().solve(x.tail(r).eval());
  backwardFront(f.v, x.data());
  EXPECT_LT((k * x - rhs).norm(), 1e-9 * (k.norm() * x.norm()));
}

TEST(DenseFront, ReportsASingularLeadingBlock) {
  Eigen::MatrixXd k = Eigen::MatrixXd::Identity(5, 5);
  k(2, 2) = 0.0;  // row and column 2 are zero
  Front f(k, 5);
  Inertia in;
  EXPECT_FALSE(factorFront(f.v, in));
}

TEST(DenseFront, ReportsALeadingBlockThatIsZeroAgainstItsCouplings) {
  // Pivot candidates 0 and 1 are zero; only a trailing row couples to them.
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(3, 3);
  k(2, 0) = k(0, 2) = 1.0;
  k(2, 2) = 1.0;
  Front f(k, 2);
  Inertia in;
  EXPECT_FALSE(factorFront(f.v, in));
}

}  // namespace
}  // namespace pitwall
