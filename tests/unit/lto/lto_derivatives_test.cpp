// The LTO NLP's sparse Jacobian and Hessian of the Lagrangian against finite differences of its
// own eval_g / eval_grad_f, on a small periodic grid with unequal intervals (as refinement makes
// them; the wrap-around coupling is covered too), for every scheme.
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "solver/lto/lto_initial_guess.hpp"
#include "solver/lto/lto_nlp.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall {
namespace {

LtoGrid smallGrid(LtoScheme scheme) {
  const std::vector<double> node_s = {0.0, 0.5, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 3.5, 4.5, 5.0, 5.5};
  return makeLtoGridAt(node_s, 6.0, scheme, [](double s) {
    return StageData{0.1 * std::sin(1.4 * s), 1.6, 1.4};
  });
}

class LtoDerivatives : public ::testing::TestWithParam<LtoScheme> {};

struct Problem {
  Ipopt::SmartPtr<LtoNlp> nlp;
  int n = 0, m = 0, nnz_jac = 0, nnz_h = 0;
};

Problem makeProblem(LtoScheme scheme) {
  const VehicleParams p = defaultVehicle();
  const LtoGrid grid = smallGrid(scheme);
  Problem pr;
  // Ipopt's SmartPtr takes ownership of a new'd TNLP; that is its only construction idiom.
  // With an energy budget, so its row over every point (and the default car's power row at each)
  // is checked too.
  pr.nlp = new LtoNlp(p, grid, 25.0, ltoInitialGuess(p, grid, 25.0), {}, 0.05);
  Ipopt::TNLP::IndexStyleEnum style;
  pr.nlp->get_nlp_info(pr.n, pr.m, pr.nnz_jac, pr.nnz_h, style);
  return pr;
}

std::vector<double> perturbedPoint(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> z(n);
  for (int i = 0; i < n; ++i) {
    const int var = i % kStageVars;
    const double scale[kStageVars] = {0.5, 0.2, 3.0, 0.4, 0.5, 0.2, 0.5, 1.0, 3.0};
    z[i] = (var == 2 ? 10.0 : 0.0) + scale[var] * u(rng);
  }
  return z;
}

TEST_P(LtoDerivatives, SparseJacobianMatchesFiniteDifferences) {
  Problem pr = makeProblem(GetParam());
  const auto z = perturbedPoint(pr.n, 3);
  std::vector<int> rows(pr.nnz_jac), cols(pr.nnz_jac);
  ASSERT_TRUE(pr.nlp->eval_jac_g(pr.n, z.data(), true, pr.m, pr.nnz_jac, rows.data(), cols.data(),
                                 nullptr));
  std::vector<double> values(pr.nnz_jac);
  ASSERT_TRUE(
      pr.nlp->eval_jac_g(pr.n, z.data(), true, pr.m, pr.nnz_jac, nullptr, nullptr, values.data()));
  std::vector<double> dense(static_cast<size_t>(pr.m) * pr.n, 0.0);
  for (int e = 0; e < pr.nnz_jac; ++e) dense[rows[e] * pr.n + cols[e]] += values[e];

  std::vector<double> gp(pr.m), gm(pr.m);
  for (int j = 0; j < pr.n; ++j) {
    auto zp = z, zm = z;
    const double h = 1e-6 * std::max(1.0, std::abs(z[j]));
    zp[j] += h;
    zm[j] -= h;
    pr.nlp->eval_g(pr.n, zp.data(), true, pr.m, gp.data());
    pr.nlp->eval_g(pr.n, zm.data(), true, pr.m, gm.data());
    for (int i = 0; i < pr.m; ++i) {
      const double fd = (gp[i] - gm[i]) / (2 * h);
      ASSERT_NEAR(dense[i * pr.n + j], fd, 1e-5 * std::max(1.0, std::abs(fd)))
          << "row " << i << " col " << j;
    }
  }
}

TEST_P(LtoDerivatives, HessianOfLagrangianMatchesFiniteDifferences) {
  Problem pr = makeProblem(GetParam());
  const auto z = perturbedPoint(pr.n, 5);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> lambda(pr.m);
  for (double& l : lambda) l = u(rng);
  const double sigma = 0.7;

  std::vector<int> rows(pr.nnz_jac), cols(pr.nnz_jac);
  pr.nlp->eval_jac_g(pr.n, z.data(), true, pr.m, pr.nnz_jac, rows.data(), cols.data(), nullptr);
  // Gradient of the Lagrangian: sigma grad f + J^T lambda.
  auto lagrangianGradient = [&](const std::vector<double>& at) {
    std::vector<double> grad(pr.n), jac(pr.nnz_jac);
    pr.nlp->eval_grad_f(pr.n, at.data(), true, grad.data());
    for (double& g : grad) g *= sigma;
    pr.nlp->eval_jac_g(pr.n, at.data(), true, pr.m, pr.nnz_jac, nullptr, nullptr, jac.data());
    for (int e = 0; e < pr.nnz_jac; ++e) grad[cols[e]] += lambda[rows[e]] * jac[e];
    return grad;
  };

  std::vector<int> hr(pr.nnz_h), hc(pr.nnz_h);
  ASSERT_TRUE(pr.nlp->eval_h(pr.n, z.data(), true, sigma, pr.m, lambda.data(), true, pr.nnz_h,
                             hr.data(), hc.data(), nullptr));
  std::vector<double> hv(pr.nnz_h);
  ASSERT_TRUE(pr.nlp->eval_h(pr.n, z.data(), true, sigma, pr.m, lambda.data(), true, pr.nnz_h,
                             nullptr, nullptr, hv.data()));
  std::vector<double> dense(static_cast<size_t>(pr.n) * pr.n, 0.0);
  for (int e = 0; e < pr.nnz_h; ++e) {
    ASSERT_GE(hr[e], hc[e]) << "Ipopt wants the lower triangle";
    dense[hr[e] * pr.n + hc[e]] += hv[e];
    if (hr[e] != hc[e]) dense[hc[e] * pr.n + hr[e]] += hv[e];
  }
  for (int j = 0; j < pr.n; ++j) {
    auto zp = z, zm = z;
    const double h = 1e-6 * std::max(1.0, std::abs(z[j]));
    zp[j] += h;
    zm[j] -= h;
    const auto gp = lagrangianGradient(zp);
    const auto gm = lagrangianGradient(zm);
    for (int i = 0; i < pr.n; ++i) {
      const double fd = (gp[i] - gm[i]) / (2 * h);
      ASSERT_NEAR(dense[i * pr.n + j], fd, 1e-4 * std::max(1.0, std::abs(fd)))
          << "H(" << i << "," << j << ")";
    }
  }
}

TEST_P(LtoDerivatives, ObjectiveGradientMatchesFiniteDifferences) {
  Problem pr = makeProblem(GetParam());
  const auto z = perturbedPoint(pr.n, 13);
  std::vector<double> grad(pr.n);
  ASSERT_TRUE(pr.nlp->eval_grad_f(pr.n, z.data(), true, grad.data()));
  for (int j = 0; j < pr.n; ++j) {
    auto zp = z, zm = z;
    const double h = 1e-6 * std::max(1.0, std::abs(z[j]));
    zp[j] += h;
    zm[j] -= h;
    double fp = 0, fm = 0;
    pr.nlp->eval_f(pr.n, zp.data(), true, fp);
    pr.nlp->eval_f(pr.n, zm.data(), true, fm);
    EXPECT_NEAR(grad[j], (fp - fm) / (2 * h), 1e-6);
  }
}

std::string schemeName(const ::testing::TestParamInfo<LtoScheme>& param) {
  return param.param == LtoScheme::Euler ? "Euler" : "HermiteSimpson";
}

INSTANTIATE_TEST_SUITE_P(Schemes, LtoDerivatives,
                         ::testing::Values(LtoScheme::Euler, LtoScheme::HermiteSimpson),
                         schemeName);

}  // namespace
}  // namespace pitwall
