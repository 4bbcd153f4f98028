#pragma once

#include <vector>

#include "solver/vehicle/vehicle_schema.hpp"

namespace pitwall {

// The `plant` section of the vehicle JSON (PlantParams), as rows of the vehicle field table.
std::vector<VehicleField> plantFields();

}  // namespace pitwall
