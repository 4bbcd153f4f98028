#include "solver/lto/race_line_sampling.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "solver/lto/collocation_interpolant.hpp"
#include "solver/lto/path_consistency.hpp"
#include "solver/track/periodic_coordinate.hpp"
#include "solver/track/track.hpp"

namespace pitwall {
namespace {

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
  pt.psi = wrapAngle(heading);
  const double v = pt.speed();
  pt.kappa = pt.normalAcceleration() / (v * v);
  return pt;
}

// Where the steering rate turns at its limit the model's curvature changes sign within ~20 cm
// (autoX_Vaudoise_Sponso centre line, s = 33.8 m); rows 0.5 m apart average that kink, and that
// file bent 0.8 m/s^2 (6.3% of the grip) more than the car did. No mesh refinement can fix
// that; closer rows do.
// 0.5 m down to 12.5 cm. Rows much closer would turn the interpolant's micrometre defects into
// curvature (1e-6 m over (3 cm)^2 is 1e-3 /m).
constexpr int kMaxRowHalvings = 2;

}  // namespace

SampledRaceLine sampleRaceLine(const Track& track, const VehicleParams& vehicle,
                               const LtoGrid& grid, const std::vector<double>& z,
                               double max_spacing_m, double excess_tolerance) {
  const int ppi = grid.points_per_interval;
  const int points = grid.pointCount();
  const int intervals = grid.intervalCount();
  SampledRaceLine line;
  std::vector<RaceLinePoint>& out = line.points;
  // Forward Euler (one point per interval) has no interpolant: its nodes are the line.
  const bool euler = ppi == 1;
  out.reserve(static_cast<std::size_t>(grid.length / max_spacing_m) + points);

  const CollocationInterpolant line_of(vehicle, grid, z);
  // The time at the start of each interval, by the scheme's quadrature.
  std::vector<double> interval_start_time(static_cast<std::size_t>(intervals) + 1, 0.0);
  for (int k = 0; k < intervals; ++k) {
    interval_start_time[k + 1] = interval_start_time[k] +
                                 line_of.timeWithin(k, grid.s[k * ppi] + grid.interval_ds[k]) +
                                 (euler ? grid.interval_ds[k] * line_of.timeRate(k) : 0.0);
  }
  auto row_at = [&](double s, int k) {
    RaceLinePoint pt = describePoint(track, vehicle, s, line_of.at(k, s));
    pt.time = interval_start_time[k] + line_of.timeWithin(k, s);
    pt.interval = k;
    return pt;
  };

  // Rows on a uniform grid in s, independent of the mesh (refinement makes intervals of a few
  // centimetres). Closer rows only where a row is flagged do not work: the circle through
  // unequally spaced rows is itself off by about (h2 - h1) / 3 dkappa/ds, which was 3% of the
  // grip at a 0.5 / 0.25 m step on FSG at 15 m/s. So the whole lap is sampled again.
  double spacing = max_spacing_m;
  for (int halving = 0;; ++halving) {
    out.clear();
    const int rows = euler ? points : static_cast<int>(std::ceil(grid.length / spacing));
    const double row_ds = grid.length / rows;
    int k = 0;
    for (int row = 0; row < rows; ++row) {
      const double s = euler ? grid.s[row] : row * row_ds;
      while (k + 1 < intervals && grid.s[(k + 1) * ppi] <= s) ++k;
      out.push_back(row_at(s, k));
    }
    if (euler || halving == kMaxRowHalvings || out.size() < 3) break;
    const std::vector<double> excess = pathAccelExcess(out, vehicle);
    if (*std::max_element(excess.begin(), excess.end()) <= excess_tolerance) break;
    spacing *= 0.5;
  }
  // Lap time by the scheme's own quadrature of 1 / s-dot (the objective without regularisers).
  line.lap_time_s = 0.0;
  for (int q = 0; q < intervals; ++q) {
    const int a0 = q * ppi;
    const int a1 = (a0 + ppi) % points;
    line.lap_time_s +=
        grid.interval_ds[q] *
        (euler
             ? line_of.timeRate(a0)
             : (line_of.timeRate(a0) + 4 * line_of.timeRate(a0 + 1) + line_of.timeRate(a1)) / 6.0);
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
