#pragma once

// Does the exported race line describe the trajectory the model drove? Its curvature is taken
// from the points' x, y alone (the circle through each point and its two neighbours, as a
// consumer interpolating the file would see it) and compared with the model's normal
// acceleration at the point.

#include <vector>

#include "solver/lto/lto_result.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// lambda D g with the smaller axle's D: the model's lateral acceleration limit without aero.
double gripAcceleration(const VehicleParams& vehicle);

// Signed curvature of the circle through a, b, c (0 when two points coincide).
double threePointCurvature(double ax, double ay, double bx, double by, double cx, double cy);

struct PathConsistency {
  double max_excess = 0.0;      // max of (v^2 |kappa_xy| - |a_n|) / grip_accel
  double max_path_accel = 0.0;  // max of v^2 |kappa_xy| [m/s^2]
  double grip_accel = 0.0;      // lambda D g [m/s^2]
  double worst_s = 0.0;         // centre-line s of the largest excess [m]
};

// Per point (v^2 |kappa_xy| - |a_n|) / grip_accel; points form a closed loop.
std::vector<double> pathAccelExcess(const std::vector<RaceLinePoint>& points,
                                    const VehicleParams& vehicle);

// Points form a closed loop (the last connects to the first).
PathConsistency measurePathConsistency(const std::vector<RaceLinePoint>& points,
                                       const VehicleParams& vehicle);

}  // namespace pitwall
