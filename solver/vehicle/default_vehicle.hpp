#pragma once

#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// The car every vehicle file starts from: AMZ "gotthard" (2018) as FSSIM models it, plus our own
// choices for what FSSIM does not give. docs/vehicle.md gives the source or reason of each value.
VehicleParams defaultVehicle();

}  // namespace pitwall
