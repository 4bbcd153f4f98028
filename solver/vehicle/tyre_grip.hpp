#pragma once

#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// The vehicle with both tyres' grip D scaled: a car with `scale` of its file's grip (the
// controller's believed grip, the grip observer's finite differences in it).
inline VehicleParams withTyreGripScaled(VehicleParams v, double scale) {
  v.tire_front.D *= scale;
  v.tire_rear.D *= scale;
  return v;
}

}  // namespace pitwall
