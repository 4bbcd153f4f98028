#include "solver/vehicle/vehicle_error.hpp"

#include <utility>

namespace pitwall {

VehicleError::VehicleError(std::string key, const std::string& detail)
    : std::runtime_error(key.empty() ? detail : key + ": " + detail), key_(std::move(key)) {}

VehicleError::VehicleError(Verbatim, std::string key, const std::string& message)
    : std::runtime_error(message), key_(std::move(key)) {}

VehicleError VehicleError::withContext(const std::string& context) const {
  return VehicleError(Verbatim{}, key_, context + ": " + what());
}

}  // namespace pitwall
