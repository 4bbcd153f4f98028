#include "solver/lto/lto_vehicle.hpp"

#include <algorithm>

namespace pitwall {
namespace {

// The rows of a Hermite-Simpson line between its collocation points pass the bounds the points
// keep by up to 2 mm once refined (lto_solver.cpp, kRefineTrackViolation; 1.9 mm on FSG and
// Norisring, 0.7 mm on track_1). So its bounds sit this much inside the corridor, and no
// exported row leaves the corridor the controller keeps. Euler's rows are its nodes: no
// allowance.
constexpr double kCorridorAllowanceM = 0.005;

}  // namespace

VehicleParams ltoVehicle(const VehicleParams& file_vehicle, const LtoOptions& options) {
  VehicleParams vehicle = withModel(file_vehicle, options.model);
  vehicle.model_steering_lag = 0.0;
  vehicle.model_motor_lag = 0.0;
  return vehicle;
}

double ltoSpeedLimit(const VehicleParams& vehicle, const LtoOptions& options) {
  return options.vx_max ? std::min(*options.vx_max, vehicle.vx_max) : vehicle.vx_max;
}

double ltoInset(const VehicleParams& vehicle, LtoScheme scheme) {
  return vehicle.edge_margin + (scheme == LtoScheme::Euler ? 0.0 : kCorridorAllowanceM);
}

}  // namespace pitwall
