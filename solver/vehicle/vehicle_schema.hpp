#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall {

// Accepted interval of one numeric parameter. Values above unitsAbove are not merely out of range
// but most likely given in another unit (grams, millimetres, degrees, km/h, D in newtons), and
// the error says so.
struct ParamRange {
  double lo;
  bool loOpen;
  double hi;
  bool hiOpen;
  double unitsAbove;
};

// One numeric leaf of the vehicle JSON document, bound to its VehicleParams member. The single
// table of these drives reading, writing and range checks, so the three cannot disagree.
struct VehicleField {
  std::string path;  // JSON path, "mass_kg" or "tire_front.C"
  std::string unit;  // SI unit for messages, "-" when dimensionless
  double& (*member)(VehicleParams&);
  ParamRange range;
  std::vector<std::string> aliases;  // spellings users try instead (paper, fssim, MPCC)
};

// Every numeric field, in document order.
const std::vector<VehicleField>& vehicleFields();

// The field with this JSON path, or nullptr.
const VehicleField* findVehicleField(std::string_view path);

// The JSON key of the free-text vehicle name; the only non-numeric key.
inline constexpr std::string_view kVehicleNameKey = "name";

}  // namespace pitwall
