#include "solver/sim/plant_kind.hpp"

namespace pitwall {

const char* toString(PlantKind kind) {
  return kind == PlantKind::Full ? "full" : "model";
}

std::optional<PlantKind> parsePlantKind(std::string_view s) {
  if (s == "model") return PlantKind::Model;
  if (s == "full") return PlantKind::Full;
  return std::nullopt;
}

}  // namespace pitwall
