#include "solver/identify/vehicle_identification.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "solver/model/bicycle_model.hpp"
#include "solver/model/model_state.hpp"

namespace pitwall {
namespace {

constexpr int kParameters = 3;
constexpr int kChannels = 3;
using Theta = Eigen::Matrix<double, kParameters, 1>;  // each parameter over its nominal value
using Residual = Eigen::Matrix<double, kChannels, 1>;

const std::array<const char*, kParameters> kKeys = {"tire_front.D", "tire_rear.D", "mass_kg"};
const std::array<const char*, kChannels> kChannelNames = {"dvx_mps2", "dvy_mps2", "dr_radps2"};

std::array<double, kParameters> nominalValues(const VehicleParams& v) {
  return {v.tire_front.D, v.tire_rear.D, v.mass};
}

VehicleParams withValues(VehicleParams v, const std::array<double, kParameters>& values) {
  v.tire_front.D = values[0];
  v.tire_rear.D = values[1];
  v.mass = values[2];
  return v;
}

// The model the residuals are taken with: the logged delta and T are the actuators' actual
// positions, so no lag stands between them and the forces.
VehicleParams fitModel(const VehicleParams& nominal, const Theta& theta, ModelKind model) {
  const std::array<double, kParameters> base = nominalValues(nominal);
  std::array<double, kParameters> values{};
  for (int i = 0; i < kParameters; ++i) values[i] = base[i] * theta[i];
  VehicleParams v = withModel(withValues(nominal, values), model);
  v.model_steering_lag = 0.0;
  v.model_motor_lag = 0.0;
  return v;
}

Residual residual(const VehicleParams& p, const MotionSample& m) {
  const ModelState<double> d = measuredStateDerivative(p, m.vx, m.vy, m.r, m.delta, m.T);
  return {m.dvx - d.vx, m.dvy - d.vy, m.dr - d.r};
}

struct Evaluation {
  std::vector<Residual> residuals;
  double cost = 0.0;  // weighted sum of squares
};

Evaluation evaluate(const VehicleParams& nominal, const Theta& theta, ModelKind model,
                    const std::vector<MotionSample>& samples, const Residual& weight) {
  const VehicleParams p = fitModel(nominal, theta, model);
  Evaluation e;
  e.residuals.reserve(samples.size());
  for (const MotionSample& m : samples) {
    const Residual r = residual(p, m);
    e.cost += r.cwiseProduct(r).dot(weight);
    e.residuals.push_back(r);
  }
  if (!std::isfinite(e.cost)) e.cost = HUGE_VAL;
  return e;
}

Residual channelRms(const std::vector<Residual>& residuals) {
  Residual sum = Residual::Zero();
  for (const Residual& r : residuals) sum += r.cwiseProduct(r);
  return (sum / static_cast<double>(residuals.size())).cwiseSqrt();
}

// The inverse of the weighted normal matrix; a parameter the log leaves out of it (a column of
// the Jacobian at about zero: the grip on a straight) gets an infinite variance, and the others
// the inverse of the rest.
Eigen::Matrix<double, kParameters, kParameters> covarianceOf(
    const Eigen::Matrix<double, kParameters, kParameters>& normal) {
  const double largest = normal.diagonal().cwiseAbs().maxCoeff();
  std::vector<int> seen;
  for (int i = 0; i < kParameters; ++i) {
    if (normal(i, i) > 1e-12 * largest) seen.push_back(i);
  }
  Eigen::Matrix<double, kParameters, kParameters> covariance =
      Eigen::Matrix<double, kParameters, kParameters>::Zero();
  for (int i = 0; i < kParameters; ++i) covariance(i, i) = HUGE_VAL;
  const int n = static_cast<int>(seen.size());
  if (n == 0) return covariance;
  Eigen::MatrixXd sub(n, n);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) sub(a, b) = normal(seen[a], seen[b]);
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(sub);
  if (!lu.isInvertible()) return covariance;
  const Eigen::MatrixXd inverse = lu.inverse();
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) covariance(seen[a], seen[b]) = inverse(a, b);
  }
  return covariance;
}

Residual channelWeights(const Residual& rms) {
  constexpr double kFloor = 1e-6;  // m/s^2, rad/s^2: far below any sensor's noise
  return rms.cwiseMax(kFloor).cwiseProduct(rms.cwiseMax(kFloor)).cwiseInverse();
}

double lag1Autocorrelation(const std::vector<Residual>& residuals, int channel) {
  double num = 0.0, den = 0.0;
  for (std::size_t k = 0; k < residuals.size(); ++k) {
    den += residuals[k][channel] * residuals[k][channel];
    if (k > 0) num += residuals[k][channel] * residuals[k - 1][channel];
  }
  return den > 0.0 ? num / den : 0.0;
}

// d residual / d theta at every sample, by central differences (three parameters: six model
// evaluations a sample, a few milliseconds a lap).
std::vector<Eigen::Matrix<double, kChannels, kParameters>> jacobians(
    const VehicleParams& nominal, const Theta& theta, ModelKind model,
    const std::vector<MotionSample>& samples) {
  constexpr double kStep = 1e-5;
  std::vector<Eigen::Matrix<double, kChannels, kParameters>> J(samples.size());
  for (int i = 0; i < kParameters; ++i) {
    Theta up = theta, down = theta;
    up[i] += kStep;
    down[i] -= kStep;
    const VehicleParams pu = fitModel(nominal, up, model);
    const VehicleParams pd = fitModel(nominal, down, model);
    for (std::size_t k = 0; k < samples.size(); ++k) {
      J[k].col(i) = (residual(pu, samples[k]) - residual(pd, samples[k])) / (2.0 * kStep);
    }
  }
  return J;
}

}  // namespace

VehicleIdentification identifyVehicle(const VehicleParams& nominal,
                                      const std::vector<MotionSample>& samples,
                                      const IdentificationOptions& options) {
  if (samples.size() < options.min_samples) {
    throw IdentificationError("the log has " + std::to_string(samples.size()) +
                              " usable rows (evenly spaced, faster than the minimum speed); "
                              "identification needs at least " +
                              std::to_string(options.min_samples) + ", about a lap");
  }
  const std::array<double, kParameters> base = nominalValues(nominal);
  for (int i = 0; i < kParameters; ++i) {
    if (!(std::fabs(base[i]) > 0.0)) {
      throw IdentificationError(std::string("the vehicle's ") + kKeys[i] +
                                " is 0: there is nothing to scale");
    }
  }
  Theta theta = Theta::Ones();
  const Evaluation at_nominal = evaluate(nominal, theta, options.model, samples, Residual::Ones());
  const Residual rms_nominal = channelRms(at_nominal.residuals);
  if (!rms_nominal.allFinite()) {
    throw IdentificationError("the model's accelerations at the logged states are not finite");
  }
  // Fixed weights for the iteration, from the nominal fit: each channel counts by its own
  // scale, so that m/s^2 and rad/s^2 add up. A channel the nominal model already explains
  // exactly (a straight: no lateral motion) keeps a floor.
  const Residual weight = channelWeights(rms_nominal);
  Evaluation current = evaluate(nominal, theta, options.model, samples, weight);
  int iterations = 0;
  for (; iterations < options.max_iterations; ++iterations) {
    const auto J = jacobians(nominal, theta, options.model, samples);
    Eigen::Matrix<double, kParameters, kParameters> normal =
        Eigen::Matrix<double, kParameters, kParameters>::Zero();
    Theta gradient = Theta::Zero();
    for (std::size_t k = 0; k < samples.size(); ++k) {
      normal += J[k].transpose() * weight.asDiagonal() * J[k];
      gradient += J[k].transpose() * weight.asDiagonal() * current.residuals[k];
    }
    const Theta step = -normal.ldlt().solve(gradient);
    if (!step.allFinite()) break;
    double scale = 1.0;
    bool improved = false;
    for (int halving = 0; halving < 20; ++halving, scale *= 0.5) {
      const Theta trial = theta + scale * step;
      if (trial.minCoeff() <= 0.05) continue;  // a parameter flipping sign is no car
      Evaluation e = evaluate(nominal, trial, options.model, samples, weight);
      if (e.cost < current.cost) {
        theta = trial;
        current = std::move(e);
        improved = true;
        break;
      }
    }
    if (!improved || (scale * step).cwiseAbs().maxCoeff() < 1e-9) break;
  }

  // The covariance with each channel's residual variance at the optimum, widened by the
  // largest variance inflation (1 + rho) / (1 - rho) of lag-1 correlated residuals: the rows of
  // a 40 Hz log are not independent measurements.
  const Residual rms = channelRms(current.residuals);
  const Residual final_weight = channelWeights(rms);
  const auto J = jacobians(nominal, theta, options.model, samples);
  Eigen::Matrix<double, kParameters, kParameters> normal =
      Eigen::Matrix<double, kParameters, kParameters>::Zero();
  for (const auto& Jk : J) normal += Jk.transpose() * final_weight.asDiagonal() * Jk;
  double inflation = 1.0;
  VehicleIdentification out;
  for (int c = 0; c < kChannels; ++c) {
    const double rho = lag1Autocorrelation(current.residuals, c);
    const double clipped = std::min(rho, 0.999);
    if (clipped > 0.0) inflation = std::max(inflation, (1.0 + clipped) / (1.0 - clipped));
    out.channels.push_back({kChannelNames[c], rms_nominal[c], rms[c], rho});
  }
  const Eigen::Matrix<double, kParameters, kParameters> covariance =
      covarianceOf(normal) * inflation;
  std::array<double, kParameters> values{};
  std::ostringstream undetermined;
  for (int i = 0; i < kParameters; ++i) {
    values[i] = base[i] * theta[i];
    IdentifiedParameter p;
    p.key = kKeys[i];
    p.nominal = base[i];
    p.value = values[i];
    p.std_error = std::fabs(base[i]) * std::sqrt(std::max(covariance(i, i), 0.0));
    p.ci95_low = p.value - 1.96 * p.std_error;
    p.ci95_high = p.value + 1.96 * p.std_error;
    if (!std::isfinite(p.std_error) ||
        p.std_error > options.max_relative_std_error * std::fabs(p.value)) {
      undetermined << (undetermined.tellp() > 0 ? ", " : "") << p.key << " ("
                   << (std::isfinite(p.std_error) ? std::to_string(p.std_error) : "inf")
                   << " standard error on " << p.value << ")";
    }
    out.parameters.push_back(p);
  }
  if (undetermined.tellp() > 0) {
    throw IdentificationError("the log does not determine " + undetermined.str() +
                              ": it needs corners near the grip limit on both axles and "
                              "full-throttle acceleration");
  }
  out.samples = static_cast<int>(samples.size());
  out.effective_samples = static_cast<double>(samples.size()) / inflation;
  out.iterations = iterations;
  out.vehicle = withValues(nominal, values);
  return out;
}

std::vector<SampleResidual> sampleResiduals(const VehicleParams& nominal,
                                            const VehicleIdentification& identification,
                                            const std::vector<MotionSample>& samples,
                                            ModelKind model) {
  const VehicleParams before = fitModel(nominal, Theta::Ones(), model);
  const VehicleParams after = fitModel(identification.vehicle, Theta::Ones(), model);
  std::vector<SampleResidual> out;
  out.reserve(samples.size());
  for (const MotionSample& m : samples) {
    const Residual a = residual(before, m);
    const Residual b = residual(after, m);
    out.push_back({m.time, {a[0], a[1], a[2]}, {b[0], b[1], b[2]}});
  }
  return out;
}

}  // namespace pitwall
