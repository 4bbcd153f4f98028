#pragma once

// What each vehicle parameter is worth in lap time at an LTO solution (docs/lto.md,
// "Sensitivities"), as LtoResult carries it.

#include <optional>
#include <string>
#include <vector>

namespace pitwall {

struct ParameterSensitivity {
  std::string key;   // the vehicle file's key, "mass_kg" or "tire_front.D"
  std::string unit;  // the key's unit, "-" when dimensionless
  double value = 0.0;
  double seconds_per_unit = 0.0;  // d(lap time)/dp [s per unit of the key]
  // d(lap time)/dp * p / 100: what the lap time gains when the parameter is scaled by 1.01
  // (a negative C grows 1% in size) [s]; none when p = 0.
  std::optional<double> seconds_per_percent;
  // d(objective)/dp, the envelope theorem's own quantity: the lap time's plus the regulariser's.
  double objective_seconds_per_unit = 0.0;
};

struct LtoSensitivities {
  bool computed = false;
  // Every physical parameter that enters the NLP of the chosen model, largest effect of 1%
  // first (parameters at 0 last, by their value per unit).
  std::vector<ParameterSensitivity> parameters;
  // The vehicle file's physical keys that do not enter this model's NLP (the `plant` section in
  // the paper's model, a rate limit the plant's tighter one replaces): their derivative is not
  // 0, it does not exist here.
  std::vector<std::string> not_in_model;
  // Whether the regulariser's share was taken off (RegularizationAdjoint); when its KKT system
  // has no unique solution, seconds_per_unit is the objective's.
  bool regularization_removed = false;
  // The regularisation that system needed (RegularizationAdjoint::delta_x, delta_c; 0 and 0 at
  // a regular solution).
  double adjoint_delta_x = 0.0;
  double adjoint_delta_c = 0.0;
  // Its refinement against the unregularised system (RegularizationAdjoint::refinements,
  // residual): 0 and 0 at a regular solution.
  int adjoint_refinements = 0;
  double adjoint_residual = 0.0;
  // With an energy budget and the regulariser's share removed: d(lap time)/d(budget) [s/kWh],
  // the budget multiplier's -lambda less the regulariser's share (LtoResult::seconds_per_kwh).
  std::optional<double> lap_seconds_per_kwh;
  double compute_time_s = 0.0;
  // Why they could not be computed for a solved line (computed false), else empty.
  std::string error;  // wall time of the computation, beside LtoResult::solve_time_s
};

}  // namespace pitwall
