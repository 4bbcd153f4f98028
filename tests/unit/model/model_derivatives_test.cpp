// The model's AD derivatives (Jet, HessianJet) against central finite differences of the very
// same double code, at random states in the operating range.
#include <array>
#include <random>

#include <gtest/gtest.h>

#include "solver/lto/lto_stage.hpp"
#include "solver/model/hessian_tape.hpp"
#include "solver/model/jet.hpp"
#include "solver/vehicle/default_vehicle.hpp"

namespace pitwall {
namespace {

std::array<double, kStageVars> randomStage(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return {0.5 * u(rng), 0.3 * u(rng), 8.0 + 5.0 * u(rng), 0.5 * u(rng), 1.0 * u(rng),
          0.3 * u(rng), 0.8 * u(rng), 2.0 * u(rng),       5.0 * u(rng)};
}

// Flattens every stage output into one vector of values.
template <typename S>
std::vector<S> flatOutputs(const StageOutputs<S>& o) {
  std::vector<S> v(o.rate.begin(), o.rate.end());
  v.push_back(o.time_rate);
  v.push_back(o.regularization);
  v.insert(v.end(), o.inequalities.begin(), o.inequalities.end());
  return v;
}

std::vector<double> outputsAt(const VehicleParams& p, const std::array<double, kStageVars>& z,
                              const StageData& d) {
  return flatOutputs(evaluateStage(p, z, d));
}

// Every model: the paper's, the car's (ModelKind::Car, four friction rows, lags modelled) and
// the car's as MPC-Curv predicts it (CarFriction::PerAxle: two rows, no combined slip).
std::array<VehicleParams, 3> allModels() {
  VehicleParams car = withModel(defaultVehicle(), ModelKind::Car);
  car.model_steering_lag = 0.03;
  car.model_motor_lag = 0.02;
  VehicleParams per_axle = car;
  per_axle.car_friction = CarFriction::PerAxle;
  return {defaultVehicle(), car, per_axle};
}

void expectJetGradientMatchesFiniteDifferences(const VehicleParams& p) {
  const StageData d{0.08, 1.5, 1.5};
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const auto z = randomStage(rng);
    std::array<Jet<kStageVars>, kStageVars> zj;
    for (int i = 0; i < kStageVars; ++i) zj[i] = Jet<kStageVars>::variable(z[i], i);
    const auto jets = flatOutputs(evaluateStage(p, zj, d));
    for (int j = 0; j < kStageVars; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(z[j]));
      auto zp = z, zm = z;
      zp[j] += h;
      zm[j] -= h;
      const auto fp = outputsAt(p, zp, d);
      const auto fm = outputsAt(p, zm, d);
      for (size_t o = 0; o < jets.size(); ++o) {
        const double fd = (fp[o] - fm[o]) / (2 * h);
        EXPECT_NEAR(jets[o].g[j], fd, 1e-6 * std::max(1.0, std::abs(fd)))
            << "output " << o << " wrt var " << j << " trial " << trial;
      }
    }
  }
}

TEST(ModelDerivatives, JetGradientMatchesFiniteDifferences) {
  for (const VehicleParams& p : allModels()) {
    SCOPED_TRACE(toString(p.model));
    expectJetGradientMatchesFiniteDifferences(p);
  }
}

void expectHessianJetMatchesFiniteDifferencesOfJetGradient(const VehicleParams& p) {
  const StageData d{-0.12, 1.5, 1.5};
  std::mt19937 rng(11);
  using H = HessianJet<kStageVars>;
  using J = Jet<kStageVars>;
  auto gradients = [&](const std::array<double, kStageVars>& z) {
    std::array<J, kStageVars> zj;
    for (int i = 0; i < kStageVars; ++i) zj[i] = J::variable(z[i], i);
    return flatOutputs(evaluateStage(p, zj, d));
  };
  for (int trial = 0; trial < 10; ++trial) {
    const auto z = randomStage(rng);
    std::array<H, kStageVars> zh;
    for (int i = 0; i < kStageVars; ++i) zh[i] = H::variable(z[i], i);
    const auto hess = flatOutputs(evaluateStage(p, zh, d));
    const auto first = gradients(z);
    for (int j = 0; j < kStageVars; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(z[j]));
      auto zp = z, zm = z;
      zp[j] += h;
      zm[j] -= h;
      const auto gp = gradients(zp);
      const auto gm = gradients(zm);
      for (size_t o = 0; o < hess.size(); ++o) {
        EXPECT_NEAR(hess[o].v, first[o].v, 1e-12 * std::max(1.0, std::abs(first[o].v)));
        for (int i = 0; i < kStageVars; ++i) {
          EXPECT_NEAR(hess[o].g[i], first[o].g[i], 1e-10 * std::max(1.0, std::abs(first[o].g[i])));
          const double fd = (gp[o].g[i] - gm[o].g[i]) / (2 * h);
          EXPECT_NEAR(hess[o].h(i, j), fd, 2e-5 * std::max(1.0, std::abs(fd)))
              << "output " << o << " d2/d" << i << "d" << j;
        }
      }
    }
  }
}

TEST(ModelDerivatives, HessianJetMatchesFiniteDifferencesOfJetGradient) {
  for (const VehicleParams& p : allModels()) {
    SCOPED_TRACE(toString(p.model));
    expectHessianJetMatchesFiniteDifferencesOfJetGradient(p);
  }
}

TEST(ModelDerivatives, JetElementaryFunctionsAreExact) {
  using H = HessianJet<1>;
  const double x0 = 0.37;
  const H x = H::variable(x0, 0);
  const H f = atan(x) * sin(x) / sqrt(x) + tan(x) * cos(x) - 1.0 / x;
  auto value = [](double t) {
    return std::atan(t) * std::sin(t) / std::sqrt(t) + std::tan(t) * std::cos(t) - 1.0 / t;
  };
  // Central differences with their truncation error O(h^2) bounded by the tolerances.
  const double h1 = 1e-5;
  const double d1 = (value(x0 + h1) - value(x0 - h1)) / (2 * h1);
  const double h2 = 1e-4;
  const double d2 = (value(x0 + h2) - 2 * value(x0) + value(x0 - h2)) / (h2 * h2);
  EXPECT_NEAR(f.v, value(x0), 1e-14);
  EXPECT_NEAR(f.g[0], d1, 1e-7 * std::abs(d1));
  EXPECT_NEAR(f.h(0, 0), d2, 1e-5 * std::abs(d2));
}

// The LTO's Hessians come from the tape (hessian_tape.hpp): it must give HessianJet's Hessian of
// the same weighted sum of outputs, to roundoff, including weights of zero and of either sign.
TEST(ModelDerivatives, TapeHessianOfAWeightedSumMatchesHessianJet) {
  for (const VehicleParams& p : allModels()) {
    SCOPED_TRACE(toString(p.model));
    const StageData d{0.09, 1.5, 1.5};
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> weight(-3.0, 3.0);
    using H = HessianJet<kStageVars>;
    HessianTape<kStageVars> tape;
    for (int trial = 0; trial < 10; ++trial) {
      const auto z = randomStage(rng);
      std::array<H, kStageVars> zh;
      for (int i = 0; i < kStageVars; ++i) zh[i] = H::variable(z[i], i);
      const auto reference = flatOutputs(evaluateStage(p, zh, d));
      const auto taped = flatOutputs(evaluateStage(p, tape.variables(z), d));
      ASSERT_EQ(taped.size(), reference.size());
      H::Hessian expected = H::Hessian::Zero();
      for (std::size_t o = 0; o < taped.size(); ++o) {
        const double w = o == 3 ? 0.0 : weight(rng);
        EXPECT_NEAR(taped[o].value(), reference[o].v,
                    1e-14 * std::max(1.0, std::abs(reference[o].v)));
        tape.seed(taped[o], w);
        expected += w * reference[o].h;
      }
      H::Hessian got;
      tape.hessian(got);
      const double scale = std::max(1.0, expected.cwiseAbs().maxCoeff());
      for (int i = 0; i < kStageVars; ++i) {
        for (int j = 0; j < kStageVars; ++j) {
          EXPECT_NEAR(got(i, j), expected(i, j), 1e-12 * scale)
              << "d2/d" << i << "d" << j << " trial " << trial;
        }
      }
    }
  }
}

// Every operation the tape knows, with constants on either side, against HessianJet.
TEST(ModelDerivatives, TapeElementaryOperationsMatchHessianJet) {
  using H = HessianJet<2>;
  using T = TapeJet<2>;
  auto f = [](auto x, auto y) {
    auto a = atan(x) * sin(y) / sqrt(x) + tan(x) * cos(y) - 1.0 / x;
    auto b = (2.0 - x) * (y + 0.5) / (x * 3.0) - (y - 1.0) / 4.0 + 2.0 * y;
    auto c = -a / b;
    c += a;
    c -= b * x;
    c *= y;
    c /= x + y;
    return c;
  };
  const double x0 = 0.37;
  const double y0 = -0.8;
  const H reference = f(H::variable(x0, 0), H::variable(y0, 1));
  HessianTape<2> tape;
  const auto v = tape.variables({x0, y0});
  const T taped = f(v[0], v[1]);
  EXPECT_NEAR(taped.value(), reference.v, 1e-14);
  tape.seed(taped, 1.0);
  HessianTape<2>::Hessian got;
  tape.hessian(got);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(got(i, j), reference.h(i, j), 1e-12 * std::max(1.0, std::abs(reference.h(i, j))));
    }
  }
  // A second recording on the same tape starts afresh.
  const auto w = tape.variables({x0, y0});
  tape.seed(w[0] * w[0] * w[1], 1.0);
  tape.hessian(got);
  EXPECT_DOUBLE_EQ(got(0, 0), 2.0 * y0);
  EXPECT_DOUBLE_EQ(got(0, 1), 2.0 * x0);
  EXPECT_DOUBLE_EQ(got(1, 1), 0.0);
}

TEST(Model, LeftTurnProducesLeftwardTyreForce) {
  // DESIGN.md: with the paper's slip-angle sign a left turn has alpha_F < 0, and the fssim C < 0
  // turns that into a positive (leftward) lateral force.
  const VehicleParams p = defaultVehicle();
  State x{0, 0, 10.0, 0.0, 0.0, 0.1, 0.0};
  const auto f = modelForces(p, x);
  EXPECT_LT(f.alpha_front, 0.0);
  EXPECT_GT(f.fy_front, 0.0);
  const auto d = timeDerivative(p, x, Input{}, 0.0);
  EXPECT_GT(d.r, 0.0);
}

TEST(Model, SpaceDerivativeIsTimeDerivativeOverProgressRate) {
  const VehicleParams p = defaultVehicle();
  State x{0.3, 0.05, 12.0, 0.2, 0.4, 0.05, 0.3};
  Input u{0.5, -1.0};
  const double kappa = 0.05;
  const auto dt = timeDerivative(p, x, u, kappa);
  const auto ds = spaceDerivative(p, x, u, kappa);
  const double sdot = progressRate(x, kappa);
  EXPECT_NEAR(ds.vx * sdot, dt.vx, 1e-12);
  EXPECT_NEAR(ds.delta * sdot, dt.delta, 1e-12);
  EXPECT_NEAR(sdot, (12.0 * std::cos(0.05) - 0.2 * std::sin(0.05)) / (1 - 0.3 * 0.05), 1e-12);
}

}  // namespace
}  // namespace pitwall
