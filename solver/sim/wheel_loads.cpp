#include "solver/sim/wheel_loads.hpp"

#include <algorithm>

namespace pitwall {

WheelLoads wheelLoads(const VehicleParams& p, double vx, double ax, double ay) {
  const PlantParams& a = p.plant;
  const double weight = p.mass * p.gravity;
  const double wheelbase = p.wheelbase();
  const double downforce = a.downforce_coefficient * vx * vx;
  const double longitudinal_transfer = p.mass * ax * a.cog_height / wheelbase;
  const double front =
      p.lr / wheelbase * weight + a.aero_balance_front * downforce - longitudinal_transfer;
  const double rear =
      p.lf / wheelbase * weight + (1.0 - a.aero_balance_front) * downforce + longitudinal_transfer;
  // The roll moment m a_y h is balanced by the sides' loads w/2 either side of the centre:
  // (F_z,outer - F_z,inner) w/2 = m a_y h, so each side gains or loses m a_y h / w, shared by
  // the axles as their static loads (equal roll stiffness per unit of load).
  const double side_transfer = p.mass * ay * a.cog_height / a.track_width;
  const double front_lateral = p.lr / wheelbase * side_transfer;
  const double rear_lateral = p.lf / wheelbase * side_transfer;
  WheelLoads loads;
  loads.front_left = std::max(0.0, 0.5 * front - front_lateral);
  loads.front_right = std::max(0.0, 0.5 * front + front_lateral);
  loads.rear_left = std::max(0.0, 0.5 * rear - rear_lateral);
  loads.rear_right = std::max(0.0, 0.5 * rear + rear_lateral);
  return loads;
}

}  // namespace pitwall
