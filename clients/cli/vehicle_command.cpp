#include <iostream>

#include <nlohmann/json.hpp>

#include "clients/cli/command_line.hpp"
#include "clients/cli/commands.hpp"
#include "clients/cli/input_error.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/vehicle_json.hpp"

namespace pitwall::cli {

int runVehicleCommand(const std::vector<std::string>& args) {
  if (args.empty()) throw UsageError("expected 'vehicle default' or 'vehicle check FILE'");
  if (args[0] == "default" && args.size() == 1) {
    std::cout << vehicleToJson(defaultVehicle()).dump(2) << std::endl;
    return kExitOk;
  }
  if (args[0] == "check" && args.size() == 2) {
    return withInputErrors([&] {
      const VehicleParams v = loadVehicleFile(args[1]);
      std::cout << nlohmann::json{{"status", "ok"}, {"name", v.name}}.dump() << std::endl;
      return static_cast<int>(kExitOk);
    });
  }
  throw UsageError("expected 'vehicle default' or 'vehicle check FILE'");
}

}  // namespace pitwall::cli
