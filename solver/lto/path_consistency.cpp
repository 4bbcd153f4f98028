#include "solver/lto/path_consistency.hpp"

#include <algorithm>
#include <cmath>

namespace pitwall {

double gripAcceleration(const VehicleParams& p) {
  return p.ellipse_scale * std::min(std::abs(p.tire_front.D), std::abs(p.tire_rear.D)) * p.gravity;
}

double threePointCurvature(double ax, double ay, double bx, double by, double cx, double cy) {
  const double abx = bx - ax;
  const double aby = by - ay;
  const double bcx = cx - bx;
  const double bcy = cy - by;
  const double denominator =
      std::hypot(abx, aby) * std::hypot(bcx, bcy) * std::hypot(cx - ax, cy - ay);
  if (!(denominator > 0.0)) return 0.0;
  return 2.0 * (abx * bcy - aby * bcx) / denominator;
}

namespace {

double pathAccel(const std::vector<RaceLinePoint>& pts, std::size_t i) {
  const std::size_t n = pts.size();
  const RaceLinePoint& a = pts[(i + n - 1) % n];
  const RaceLinePoint& b = pts[i];
  const RaceLinePoint& c = pts[(i + 1) % n];
  const double v = b.speed();
  return v * v * std::abs(threePointCurvature(a.x, a.y, b.x, b.y, c.x, c.y));
}

}  // namespace

std::vector<double> pathAccelExcess(const std::vector<RaceLinePoint>& pts,
                                    const VehicleParams& vehicle) {
  const double grip = gripAcceleration(vehicle);
  std::vector<double> excess(pts.size(), 0.0);
  if (pts.size() < 3) return excess;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    excess[i] = (pathAccel(pts, i) - std::abs(pts[i].normalAcceleration())) / grip;
  }
  return excess;
}

PathConsistency measurePathConsistency(const std::vector<RaceLinePoint>& pts,
                                       const VehicleParams& vehicle) {
  PathConsistency c;
  c.grip_accel = gripAcceleration(vehicle);
  if (pts.size() < 3) return c;
  const std::vector<double> excess = pathAccelExcess(pts, vehicle);
  c.max_excess = excess[0];
  for (std::size_t i = 0; i < pts.size(); ++i) {
    c.max_path_accel = std::max(c.max_path_accel, pathAccel(pts, i));
    if (excess[i] > c.max_excess) {
      c.max_excess = excess[i];
      c.worst_s = pts[i].s;
    }
  }
  return c;
}

}  // namespace pitwall
