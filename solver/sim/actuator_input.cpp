#include "solver/sim/actuator_input.hpp"

namespace pitwall {

const char* toString(ActuatorInput input) {
  return input == ActuatorInput::Targets ? "targets" : "rates";
}

std::optional<ActuatorInput> parseActuatorInput(std::string_view s) {
  if (s == "rates") return ActuatorInput::Rates;
  if (s == "targets") return ActuatorInput::Targets;
  return std::nullopt;
}

}  // namespace pitwall
