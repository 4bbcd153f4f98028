#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace pitwall {

// Which equations of the car the LTO, MPC-Curv and the simulator's `model` plant evaluate
// (solver/model/bicycle_model.hpp, docs/vehicle.md "Models").
enum class ModelKind {
  // The paper's curvilinear bicycle model: static axle loads, the simplified Pacejka without E,
  // no aero but the drag C_r2 v^2, the friction ellipse per axle on its static load. Kept to
  // reproduce the paper's table.
  Paper,
  // The car the vehicle file describes: aero downforce (with its balance) and drag, quasi-static
  // longitudinal and lateral load transfer, the Magic Formula with E, the friction ellipse of
  // each wheel on its own load, the wheels' inertia, and (where a level asks for them) the
  // actuators' lags.
  Car,
};

const char* toString(ModelKind kind);                         // "paper" | "car"
std::optional<ModelKind> parseModelKind(std::string_view s);  // nullopt for anything else

// The race-line comment that records the model a line was planned with, "model: car", and its
// reader (a comment line with or without the leading '#'; nullopt for any other line).
std::string modelComment(ModelKind kind);
std::optional<ModelKind> parseModelComment(std::string_view line);

// A warning when a race line planned with `line` (nullopt: the file does not say) is driven by a
// controller that predicts with `controller`; nullopt when they agree or the line does not say.
std::optional<std::string> modelMismatch(std::optional<ModelKind> line, ModelKind controller);

}  // namespace pitwall
