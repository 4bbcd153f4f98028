#include "solver/identify/motion_samples.hpp"

#include <cmath>

namespace pitwall {

std::vector<MotionSample> motionSamples(const std::vector<SimLogRow>& rows,
                                        const MotionSampleOptions& options) {
  std::vector<MotionSample> samples;
  if (rows.size() < 5) return samples;
  samples.reserve(rows.size() - 4);
  for (std::size_t k = 2; k + 2 < rows.size(); ++k) {
    const double h = rows[k - 1].time - rows[k - 2].time;
    if (!(h > 0.0)) continue;
    bool even = true;
    for (std::size_t j = k - 1; j <= k + 2; ++j) {
      const double step = rows[j].time - rows[j - 1].time;
      if (std::fabs(step - h) > options.spacing_tolerance * h) even = false;
    }
    if (!even) continue;
    const SimLogRow& c = rows[k];
    if (c.vx < options.min_speed_mps) continue;
    const auto derivative = [&](double SimLogRow::*field) {
      return (-2.0 * (rows[k - 2].*field) - (rows[k - 1].*field) + (rows[k + 1].*field) +
              2.0 * (rows[k + 2].*field)) /
             (10.0 * h);
    };
    MotionSample m;
    m.time = c.time;
    m.vx = c.vx;
    m.vy = c.vy;
    m.r = c.r;
    m.delta = c.delta;
    m.T = c.T;
    m.dvx = derivative(&SimLogRow::vx);
    m.dvy = derivative(&SimLogRow::vy);
    m.dr = derivative(&SimLogRow::r);
    samples.push_back(m);
  }
  return samples;
}

}  // namespace pitwall
