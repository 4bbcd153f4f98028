#pragma once

#include <vector>

#include <Eigen/Core>

namespace pitwall {

// Whittaker-type penalised least squares on a closed, uniformly sampled curve:
//   minimise  sum |z_i - p_i|^2 + lambda * sum |third difference of z at i|^2   (indices wrap).
// Penalising the third difference penalises changes of curvature, so circles and straights pass
// unchanged while short-wavelength wiggles are removed. The filter's response to a sinusoid of
// wavelength W is 1 / (1 + lambda * (2 sin(pi h / W))^6); lambda is chosen so that the response
// is 1/2 at `cutoff_wavelength` (sharp: 0.98 at 2x, 0.015 at 0.5x the cut-off).
std::vector<Eigen::Vector2d> smoothClosedCurve(const std::vector<Eigen::Vector2d>& points,
                                               double spacing, double cutoff_wavelength);

}  // namespace pitwall
