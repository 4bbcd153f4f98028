#pragma once

// The exported race line is the trajectory the scheme describes, sampled densely enough that a
// consumer can interpolate linearly between rows, along the scheme's own interpolant
// (collocation_interpolant.hpp). Forward Euler's nodes are exported as they are.

#include <vector>

#include "solver/lto/lto_grid.hpp"
#include "solver/lto/lto_result.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

class Track;

struct SampledRaceLine {
  std::vector<RaceLinePoint> points;
  double lap_time_s = 0.0;  // the scheme's quadrature of 1 / s-dot over the lap
};

// Rows equally spaced in s, at most max_spacing_m apart, whatever the mesh (Euler: its nodes),
// with time, position, direction of travel, curvature and accelerations from the model. When
// the circle through some row and its neighbours asks for more than excess_tolerance of the
// grip above the model's normal acceleration there (pathAccelExcess), the whole lap is sampled
// again at half the spacing (twice at most).
SampledRaceLine sampleRaceLine(const Track& track, const VehicleParams& vehicle,
                               const LtoGrid& grid, const std::vector<double>& z,
                               double max_spacing_m, double excess_tolerance);

}  // namespace pitwall
