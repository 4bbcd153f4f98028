#pragma once

#include <optional>
#include <string_view>

namespace pitwall {

// Which plant the simulator integrates (docs/sim.md).
enum class PlantKind {
  Model,  // the paper's model, the MPC's own equations (reproduces the paper)
  Full,   // aero, load transfer, combined slip, actuators, wheel inertia, estimation
};

const char* toString(PlantKind kind);                         // "model" | "full"
std::optional<PlantKind> parsePlantKind(std::string_view s);  // nullopt for anything else

}  // namespace pitwall
