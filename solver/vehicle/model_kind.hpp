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

// How the car model (ModelKind::Car) shares each tyre's friction between the longitudinal and
// the lateral force (car_model.hpp, constraints.hpp frictionRows):
//   PerWheel: as the car does it. Each wheel carries its quarter of the motor force and the
//     torque vectoring's split on its own load, the lateral transfer unloading the inner wheel;
//     that force takes its share of the wheel's lateral force (combined slip), and each wheel's
//     friction ellipse is a row.
//   PerAxle: as the paper's model does it, on the car's loads. The lateral force is the pure
//     slip one, and the ellipse of each axle on the axle's load bounds the combination.
// PerAxle is the relaxation a controller needs: with PerWheel the inner wheel's row, nearly
// unloaded in a corner, forbids braking there once the car is off its plan, and the combined
// slip's coupling made the real-time iteration's linearisation swing (docs/mpc.md "The car
// model": FSG left in 5 of 6 runs per wheel, 0 of 6 per axle).
enum class CarFriction { PerWheel, PerAxle };

// The model of the levels a team drives: `pitwall lto` and `pitwall sim`, LTO and sim jobs (and
// with them the regress suites' cases), `mpc-curv`. The library's option structs keep
// ModelKind::Paper, as SimOptions keeps the model plant: the paper's table is what they
// reproduce, and a test that wants the car says so.
inline constexpr ModelKind kDefaultModel = ModelKind::Car;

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
