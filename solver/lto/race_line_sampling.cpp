#include "solver/lto/race_line_sampling.hpp"

#include <array>
#include <cmath>
#include <cstddef>

#include <Eigen/LU>

#include "solver/track/track.hpp"

namespace pitwall {
namespace {

using PointVars = std::array<double, kStageVars>;

PointVars pointVars(const std::vector<double>& z, int p) {
  PointVars out;
  for (int i = 0; i < kStageVars; ++i) out[i] = z[static_cast<std::size_t>(p) * kStageVars + i];
  return out;
}

RaceLinePoint describePoint(const Track& track, const VehicleParams& p, double s,
                            const PointVars& zv) {
  const State x = stageState(zv);
  const Input u = stageInput(zv);
  RaceLinePoint pt;
  pt.s = s;
  pt.n = x.n;
  pt.mu = x.mu;
  pt.vx = x.vx;
  pt.vy = x.vy;
  pt.r = x.r;
  pt.delta = x.delta;
  pt.T = x.T;
  pt.steer_rate = u.steer_rate;
  pt.throttle_rate = u.throttle_rate;
  const Eigen::Vector2d xy = track.toCartesian(s, x.n);
  pt.x = xy.x();
  pt.y = xy.y();
  bodyAccelerations(p, x, pt.ax, pt.ay);
  const double heading = track.heading(s) + x.mu + std::atan2(x.vy, x.vx);
  pt.psi = std::atan2(std::sin(heading), std::cos(heading));
  const double v = pt.speed();
  pt.kappa = pt.normalAcceleration() / (v * v);
  return pt;
}

// Weights on [0, 1] of the quintic through (value, slope) at t = 0, 1/2 and 1, in the order
// x0, x0', xm, xm', x1, x1' (slopes per unit t): the polynomial that matches the collocated
// states and rates at all three points of a Hermite-Simpson interval.
std::array<double, 6> quinticWeights(double t) {
  static const Eigen::Matrix<double, 6, 6> inverse = [] {
    Eigen::Matrix<double, 6, 6> conditions;
    const double at[3] = {0.0, 0.5, 1.0};
    for (int c = 0; c < 3; ++c) {
      for (int j = 0; j < 6; ++j) {
        conditions(2 * c, j) = std::pow(at[c], j);
        conditions(2 * c + 1, j) = j == 0 ? 0.0 : j * std::pow(at[c], j - 1);
      }
    }
    return Eigen::Matrix<double, 6, 6>(conditions.inverse());
  }();
  Eigen::Matrix<double, 1, 6> powers;
  for (int j = 0; j < 6; ++j) powers[j] = std::pow(t, j);
  const Eigen::Matrix<double, 1, 6> w = powers * inverse;
  return {w[0], w[1], w[2], w[3], w[4], w[5]};
}

// Integral over [0, t] of the quadratic through (0, a), (1/2, b), (1, c).
double quadraticIntegral(double a, double b, double c, double t) {
  return a * t + 0.5 * t * t * (-3 * a + 4 * b - c) + t * t * t / 3.0 * (2 * a - 4 * b + 2 * c);
}

}  // namespace

SampledRaceLine sampleRaceLine(const Track& track, const VehicleParams& vehicle,
                               const LtoGrid& grid, const std::vector<double>& z,
                               double max_spacing_m) {
  const int ppi = grid.points_per_interval;
  const int points = grid.pointCount();
  const int intervals = grid.intervalCount();
  SampledRaceLine line;
  std::vector<RaceLinePoint>& out = line.points;
  // Forward Euler (one point per interval) has no interpolant: its nodes are the line.
  const bool euler = ppi == 1;
  out.reserve(static_cast<std::size_t>(grid.length / max_spacing_m) + points);

  std::vector<std::array<double, State::kSize>> rate(points);
  std::vector<double> time_rate(points);
  for (int p = 0; p < points; ++p) {
    const PointVars zp = pointVars(z, p);
    const auto o = evaluateStage(vehicle, zp, grid.stages[p]);
    for (int i = 0; i < State::kSize; ++i) rate[p][i] = o.rate[i];
    time_rate[p] = o.time_rate;
  }

  // Rows on a uniform grid in s, independent of the mesh: refinement makes intervals of a few
  // centimetres, and rows that close would turn micrometre interpolation noise into curvature.
  const int rows = euler ? points : static_cast<int>(std::ceil(grid.length / max_spacing_m));
  const double row_ds = grid.length / rows;
  double time = 0.0;  // at the start of interval k
  int k = -1;
  int p0 = 0, p1 = 0;
  PointVars z0{}, z1{}, zm{};
  double c0 = 0.0, c1 = 0.0, cm = 0.0, h = 0.0;
  for (int row = 0; row < rows; ++row) {
    const double s = euler ? grid.s[row] : row * row_ds;
    while (k + 1 < intervals && grid.s[(k + 1) * ppi] <= s) {
      if (k >= 0) time += h * (euler ? c0 : (c0 + 4 * cm + c1) / 6.0);
      ++k;
      p0 = k * ppi;
      p1 = (p0 + ppi) % points;
      z0 = pointVars(z, p0);
      z1 = pointVars(z, p1);
      zm = euler ? z0 : pointVars(z, p0 + 1);
      c0 = time_rate[p0];
      c1 = time_rate[p1];
      cm = euler ? c0 : time_rate[p0 + 1];
      h = grid.interval_ds[k];
    }
    const double t = std::clamp((s - grid.s[p0]) / h, 0.0, 1.0);
    PointVars zs = z0;
    if (!euler && t > 0.0) {
      const std::array<double, 6> w = quinticWeights(t);
      for (int i = 0; i < State::kSize; ++i) {
        zs[i] = w[0] * z0[i] + w[2] * zm[i] + w[4] * z1[i] +
                h * (w[1] * rate[p0][i] + w[3] * rate[p0 + 1][i] + w[5] * rate[p1][i]);
      }
      for (int i = State::kSize; i < kStageVars; ++i) {
        const double a = z0[i], b = zm[i], c = z1[i];
        zs[i] = a + t * (-3 * a + 4 * b - c) + t * t * (2 * a - 4 * b + 2 * c);
      }
    }
    RaceLinePoint pt = describePoint(track, vehicle, s, zs);
    pt.time = time + h * (euler ? 0.0 : quadraticIntegral(c0, cm, c1, t));
    pt.interval = k;
    out.push_back(pt);
  }
  // Lap time by the scheme's own quadrature of 1 / s-dot (the objective without regularisers).
  line.lap_time_s = 0.0;
  for (int q = 0; q < intervals; ++q) {
    const int a0 = q * ppi;
    const int a1 = (a0 + ppi) % points;
    line.lap_time_s +=
        grid.interval_ds[q] *
        (euler ? time_rate[a0] : (time_rate[a0] + 4 * time_rate[a0 + 1] + time_rate[a1]) / 6.0);
  }
  double s_line = 0.0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].s_line = s_line;
    const RaceLinePoint& next = out[(i + 1) % out.size()];
    s_line += std::hypot(next.x - out[i].x, next.y - out[i].y);
  }
  return line;
}

}  // namespace pitwall
