#pragma once

// How the car takes the controller's command (docs/car.md, docs/sim.md):
//   Rates:   its ECU integrates the rates [d delta/dt, dT/dt] into a steering-angle and a motor
//            command, which the actuators follow;
//   Targets: the actuators take the set points themselves: a position-controlled steering motor
//            the angle delta_cmd, the motor controller the driver command T_cmd, each held until
//            the next command.
// Either way the controller's own command is the same: rates and the targets they integrate to.

#include <optional>
#include <string_view>

#include "solver/model/model_state.hpp"

namespace pitwall {

enum class ActuatorInput { Rates, Targets };

const char* toString(ActuatorInput input);                            // "rates" | "targets"
std::optional<ActuatorInput> parseActuatorInput(std::string_view s);  // nullopt for anything else

// One control period's command as the car receives it.
struct ActuatorCommand {
  Input rates;                // saturated to the rate boxes
  double delta_target = 0.0;  // the angle to reach by the end of the period [rad]
  double T_target = 0.0;      // the driver command to reach by the end of the period [-]
};

}  // namespace pitwall
