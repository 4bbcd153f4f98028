#include "solver/analysis/friction_envelope.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "solver/model/bicycle_model.hpp"
#include "solver/model/constraints.hpp"

namespace pitwall {

namespace {

constexpr double kPi = 3.141592653589793;

struct Evaluation {
  double ax = 0.0;
  double ay = 0.0;
  double worst_row = 0.0;  // the largest friction row; <= 1 is within the friction limits
  std::array<double, kFrictionConstraints> rows{};  // front, rear
};

// The one place that asks the model: at speed v_x, command T and the axles' slip angles (zero
// steering; v_y and r follow from the slips), the model's forces, its friction rows and the
// body-frame accelerations they give.
Evaluation evaluate(const VehicleParams& p, double vx, double T, double alpha_front,
                    double alpha_rear) {
  State x;
  x.vx = vx;
  x.T = T;
  x.r = vx * (std::tan(alpha_front) - std::tan(alpha_rear)) / p.wheelbase();
  x.vy = vx * std::tan(alpha_rear) + p.lr * x.r;
  const ModelForces<double> f = modelForces(p, x);
  const std::array<double, kFrictionConstraints> rows = frictionEllipse(p, f);
  Evaluation e;
  bodyAccelerations(p, x, e.ax, e.ay);
  e.worst_row = *std::max_element(rows.begin(), rows.end());
  e.rows = rows;
  return e;
}

// The slip (with the sign that gives a positive lateral force) at which the tyre's force peaks:
// sin(C atan(B a)) is largest at C atan(B a) = pi/2; a shape factor |C| <= 1 never peaks, and
// the search then ends at 1 rad.
double peakSlip(const TireParams& t) {
  const double c = std::abs(t.C);
  const double magnitude = c > 1.0 ? std::tan(kPi / (2.0 * c)) / std::abs(t.B) : 1.0;
  return (t.B * t.C * t.D >= 0.0 ? 1.0 : -1.0) * std::min(magnitude, 1.0);
}

// Largest t in [0, 1] with feasible(t), for feasible(0) true and monotone: bisection.
template <typename F>
double largestFeasible(F&& feasible) {
  if (feasible(1.0)) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (feasible(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

FrictionEnvelope frictionEnvelope(const VehicleParams& p, double vx, int samples) {
  if (!(vx > 0.0) || !std::isfinite(vx)) {
    throw std::invalid_argument("the friction envelope needs a positive speed");
  }
  samples = std::max(samples, 3);
  const auto within = [&](double T, double af, double ar) {
    return evaluate(p, vx, T, af, ar).worst_row <= 1.0 + 1e-12;
  };
  // The row of the axle whose slip is searched, only: the held axle sits on its own limit, where
  // rounding alone would flip a check of both rows and stop the search at zero slip.
  const auto axleWithin = [&](int axle, double T, double af, double ar) {
    return evaluate(p, vx, T, af, ar).rows[static_cast<std::size_t>(axle)] <= 1.0 + 1e-12;
  };
  // The commands a straight-running car can give: from the strongest braking to the strongest
  // drive within the friction rows and the throttle range.
  const double t_max = std::max(0.0, p.throttle_max);
  const double t_min = std::min(0.0, p.throttle_min);
  const double hi = t_max * largestFeasible([&](double u) { return within(u * t_max, 0.0, 0.0); });
  const double lo = t_min * largestFeasible([&](double u) { return within(u * t_min, 0.0, 0.0); });
  const double peak_front = peakSlip(p.tire_front);
  const double peak_rear = peakSlip(p.tire_rear);

  FrictionEnvelope out;
  out.vx_mps = vx;
  std::vector<double> half_ax, half_ay;
  for (int k = 0; k < samples; ++k) {
    const double T = lo + (hi - lo) * k / (samples - 1);
    double af = 0.0, ar = 0.0;
    // Each axle to its limit with the other held; passes until a model that couples the axles
    // (load transfer) settles. The paper's model is exact after the first.
    for (int pass = 0; pass < 3; ++pass) {
      af = peak_front *
           largestFeasible([&](double u) { return axleWithin(0, T, u * peak_front, ar); });
      ar = peak_rear *
           largestFeasible([&](double u) { return axleWithin(1, T, af, u * peak_rear); });
    }
    const Evaluation e = evaluate(p, vx, T, af, ar);
    half_ax.push_back(e.ax);
    half_ay.push_back(std::max(0.0, e.ay));
  }
  out.ax_mps2 = half_ax;
  out.ay_mps2 = half_ay;
  for (int k = samples - 1; k >= 0; --k) {
    out.ax_mps2.push_back(half_ax[k]);
    out.ay_mps2.push_back(-half_ay[k]);
  }
  out.max_ay_mps2 = *std::max_element(half_ay.begin(), half_ay.end());
  out.min_ax_mps2 = *std::min_element(half_ax.begin(), half_ax.end());
  out.max_ax_mps2 = *std::max_element(half_ax.begin(), half_ax.end());
  return out;
}

std::vector<double> envelopeSpeeds(double v_min, double v_max) {
  const double lo = std::max(5.0, 5.0 * std::round(v_min / 5.0));
  const double hi = std::max(lo, 5.0 * std::round(v_max / 5.0));
  const int levels = static_cast<int>(std::round((hi - lo) / 5.0)) + 1;
  const int stride = (levels + 5) / 6;
  std::vector<double> speeds;
  for (int k = 0; k < levels; k += stride) speeds.push_back(lo + 5.0 * k);
  return speeds;
}

}  // namespace pitwall
