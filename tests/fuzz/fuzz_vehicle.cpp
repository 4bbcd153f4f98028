// libFuzzer harness: the vehicle JSON reader. Any input must end in VehicleParams or a
// VehicleError.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "solver/vehicle/vehicle_error.hpp"
#include "solver/vehicle/vehicle_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)pitwall::parseVehicleJson(text);
  } catch (const pitwall::VehicleError&) {
  }
  return 0;
}
