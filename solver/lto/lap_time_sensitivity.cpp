#include "solver/lto/lap_time_sensitivity.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "solver/lto/lto_defects.hpp"
#include "solver/lto/lto_stage.hpp"
#include "solver/lto/lto_vehicle.hpp"
#include "solver/lto/regularization_adjoint.hpp"
#include "solver/model/jet.hpp"
#include "solver/vehicle/vehicle_schema.hpp"

namespace pitwall {
namespace {

// Forward differences (one model pass per parameter): the step's truncation error is ~1e-7 of
// the derivative, its rounding error ~1e-16 / 1e-7 = 1e-9 of each term; central differences
// gave the same five digits on FSG at twice the cost (docs/lto.md "Sensitivities").
constexpr double kRelativeStep = 1e-7;
// The step of a parameter at 0 (rolling resistance, torque vectoring), in its own unit.
constexpr double kStepAtZero = 1e-7;

bool isControllerWeight(const std::string& key) {
  return key.rfind("lto_weights.", 0) == 0 || key.rfind("mpc_weights.", 0) == 0;
}

using Dir = Jet<1>;

// The parameter-dependent values of the Lagrangian at one point: what the model gives there
// (with its derivative along the adjoint's direction w_x, RegularizationAdjoint) and the bounds
// it is held to.
struct PointTerms {
  StageOutputs<Dir> out;
  StageBounds box;
  std::array<double, kMaxStageInequalities> upper;
};

// The NLP's car, grid widths and speed limit for one file car, and each point's terms there.
class PointTermEvaluator {
 public:
  PointTermEvaluator(const LtoOptions& options, const LtoGrid& grid, const std::vector<double>& z,
                     const std::vector<double>* direction)
      : options_(options), grid_(grid), z_(z), direction_(direction) {}

  // along_direction: the model with its derivative along w_x (a Jet pass, dearer than a plain
  // one), else its values only (gradient parts 0).
  void evaluate(const VehicleParams& file_vehicle, bool along_direction,
                std::vector<PointTerms>& terms) const {
    const VehicleParams vehicle = ltoVehicle(file_vehicle, options_);
    const double inset_change = ltoInset(vehicle, options_.scheme) - grid_.inset;
    const double vx_max = ltoSpeedLimit(vehicle, options_);
    terms.resize(static_cast<std::size_t>(grid_.pointCount()));
    for (int p = 0; p < grid_.pointCount(); ++p) {
      StageData d = grid_.stages[p];
      d.width_left -= inset_change;
      d.width_right -= inset_change;
      const std::size_t v0 = static_cast<std::size_t>(p) * kStageVars;
      PointTerms& t = terms[static_cast<std::size_t>(p)];
      if (along_direction && direction_) {
        std::array<Dir, kStageVars> zp;
        for (int i = 0; i < kStageVars; ++i) {
          const std::size_t v = v0 + static_cast<std::size_t>(i);
          zp[i] = Dir(z_[v], Dir::Gradient::Constant((*direction_)[v]));
        }
        t.out = evaluateStage(vehicle, zp, d);
      } else {
        std::array<double, kStageVars> zp;
        std::copy_n(z_.begin() + static_cast<std::ptrdiff_t>(v0), kStageVars, zp.begin());
        const StageOutputs<double> out = evaluateStage(vehicle, zp, d);
        std::copy(out.rate.begin(), out.rate.end(), t.out.rate.begin());
        t.out.time_rate = out.time_rate;
        t.out.regularization = out.regularization;
        t.out.energy_rate = out.energy_rate;
        std::copy(out.inequalities.begin(), out.inequalities.end(), t.out.inequalities.begin());
      }
      t.box = stageVariableBounds(vehicle, d, vx_max);
      t.upper = stageInequalityUpperBounds(d);
    }
  }

 private:
  const LtoOptions& options_;
  const LtoGrid& grid_;
  const std::vector<double>& z_;
  const std::vector<double>* direction_;
};

// Weights of a linear form in the points' terms: the Lagrangian's (the multipliers,
// rearranged per point) or the adjoint's.
struct TermWeights {
  bool cost = false;  // the objective's own weights on time and regulariser
  int inequalities = 0;
  std::vector<double> rate;        // State::kSize per point, on the rates
  std::vector<double> inequality;  // `inequalities` per point, on the inequality rows
  std::vector<double> row_upper;   // the same, on their upper bounds
  std::vector<double> lower;       // per variable, on its lower bound
  std::vector<double> upper;       // per variable, on its upper bound
  double energy = 0.0;             // on the energy budget's row, sum_p w_p energy_rate_p
};

// Which part of the terms a form reads: their values, or their derivatives along w_x (where the
// bounds, free of x, have none).
enum class Part { Value, Direction };

double part(const Dir& x, Part which) {
  return which == Part::Value ? x.v : x.g[0];
}

// form(a) - form(b), and whether any term it weighs differs at all between a and b (`any`),
// and any of the model's outputs among them (`model`; else only bounds moved).
struct Difference {
  double value = 0.0;
  bool any = false;
  bool model = false;
};

Difference formDifference(const LtoGrid& grid, const TermWeights& w, Part which,
                          const std::vector<PointTerms>& a, const std::vector<PointTerms>& b) {
  Difference diff;
  auto bound = [&diff](double weight, double x, double y) {
    if (x == y) return;
    diff.any = true;
    diff.value += weight * (x - y);
  };
  auto add = [&diff](double weight, double x, double y) {
    if (x == y) return;
    diff.any = true;
    diff.model = true;
    diff.value += weight * (x - y);
  };
  for (int p = 0; p < grid.pointCount(); ++p) {
    const auto q = static_cast<std::size_t>(p);
    const PointTerms& ta = a[q];
    const PointTerms& tb = b[q];
    if (w.energy != 0.0) {
      add(w.energy * grid.time_weight[q], part(ta.out.energy_rate, which),
          part(tb.out.energy_rate, which));
    }
    if (w.cost) {
      add(grid.time_weight[q], part(ta.out.time_rate, which), part(tb.out.time_rate, which));
      add(grid.regularization_weight[q], part(ta.out.regularization, which),
          part(tb.out.regularization, which));
    }
    for (int i = 0; i < State::kSize; ++i) {
      add(w.rate[q * State::kSize + static_cast<std::size_t>(i)], part(ta.out.rate[i], which),
          part(tb.out.rate[i], which));
    }
    for (int i = 0; i < w.inequalities; ++i) {
      const std::size_t r =
          q * static_cast<std::size_t>(w.inequalities) + static_cast<std::size_t>(i);
      add(w.inequality[r], part(ta.out.inequalities[i], which),
          part(tb.out.inequalities[i], which));
      if (which == Part::Value) bound(w.row_upper[r], ta.upper[i], tb.upper[i]);
    }
    if (which == Part::Direction) continue;
    for (int c = 0; c < kStageVars; ++c) {
      const std::size_t v = q * kStageVars + static_cast<std::size_t>(c);
      bound(w.lower[v], ta.box.lower[c], tb.box.lower[c]);
      bound(w.upper[v], ta.box.upper[c], tb.box.upper[c]);
    }
  }
  return diff;
}

// sum_p w_p (R_p(a) - R_p(b)): the regulariser's own dependence on the parameter at fixed z (the
// kinematic slip angle's l_R / (l_F + l_R)).
double regularizationDifference(const LtoGrid& grid, const std::vector<PointTerms>& a,
                                const std::vector<PointTerms>& b) {
  double sum = 0.0;
  for (std::size_t q = 0; q < a.size(); ++q) {
    sum += grid.regularization_weight[q] * (a[q].out.regularization.v - b[q].out.regularization.v);
  }
  return sum;
}

// The weights per point of a row vector in the NLP's row order (lambda, or the adjoint's rows):
// the defect rows' weights on the rates (gatherRateWeights) and the inequality rows' own.
void rowWeights(const LtoGrid& grid, int inequalities, const std::vector<double>& rows,
                TermWeights& w) {
  const SchemeTable& table = schemeTable(grid.scheme);
  const int per_interval = ltoRowsPerInterval(table, inequalities);
  const auto points = static_cast<std::size_t>(grid.pointCount());
  if (rows.size() != static_cast<std::size_t>(grid.intervalCount()) * per_interval) {
    throw std::invalid_argument("lapTimeSensitivities: multipliers do not match the grid");
  }
  w.inequalities = inequalities;
  gatherRateWeights(grid, table, per_interval, rows.data(), w.rate);
  w.inequality.resize(points * static_cast<std::size_t>(inequalities));
  const int ppi = table.points_per_interval;
  for (int p = 0; p < grid.pointCount(); ++p) {
    const std::size_t row0 = static_cast<std::size_t>(p / ppi) * per_interval +
                             static_cast<std::size_t>(table.defect_blocks * State::kSize) +
                             static_cast<std::size_t>(p % ppi * inequalities);
    std::copy_n(rows.begin() + static_cast<std::ptrdiff_t>(row0), inequalities,
                w.inequality.begin() + static_cast<std::ptrdiff_t>(p) * inequalities);
  }
}

// dJ*/dp = dL/dp: L = J + lambda^T (g - u) - z_L^T (x - x_L) + z_U^T (x - x_U).
TermWeights lagrangianWeights(const VehicleParams& vehicle, const LtoGrid& grid,
                              const LtoMultipliers& m) {
  TermWeights w;
  w.cost = true;
  rowWeights(grid, stageInequalityCount(vehicle), m.lambda, w);
  const auto variables = static_cast<std::size_t>(grid.pointCount()) * kStageVars;
  if (m.z_lower.size() != variables || m.z_upper.size() != variables) {
    throw std::invalid_argument("lapTimeSensitivities: bound multipliers do not match the grid");
  }
  w.row_upper.resize(w.inequality.size());
  std::transform(w.inequality.begin(), w.inequality.end(), w.row_upper.begin(),
                 [](double l) { return -l; });
  w.lower = m.z_lower;
  w.upper.resize(variables);
  std::transform(m.z_upper.begin(), m.z_upper.end(), w.upper.begin(), [](double u) { return -u; });
  w.energy = m.energy;
  return w;
}

// The part of w^T F (RegularizationAdjoint) that the terms' values carry: w_y^T (c, g), and the
// barrier terms of the bounds, -Sigma (w_x x_bound, w_s u).
TermWeights adjointWeights(const VehicleParams& vehicle, const LtoGrid& grid,
                           const RegularizationAdjoint& adj) {
  const int inequalities = stageInequalityCount(vehicle);
  const SchemeTable& table = schemeTable(grid.scheme);
  const int per_interval = ltoRowsPerInterval(table, inequalities);
  const int defect_rows = table.defect_blocks * State::kSize;
  std::vector<double> rows(static_cast<std::size_t>(grid.intervalCount()) * per_interval);
  std::size_t eq = 0;
  std::size_t ineq = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const bool defect = static_cast<int>(r % static_cast<std::size_t>(per_interval)) < defect_rows;
    rows[r] = defect ? adj.equality[eq++] : adj.inequality[ineq++];
  }
  TermWeights w;
  rowWeights(grid, inequalities, rows, w);
  // The budget's row (the last inequality): w's entry there weighs the lap's energy.
  if (adj.lap_rows == 1) w.energy = adj.inequality.back();
  w.row_upper.resize(adj.slack.size());
  for (std::size_t d = 0; d < adj.slack.size(); ++d) {
    w.row_upper[d] = -adj.slack[d] * adj.sigma_slack[d];
  }
  w.lower.resize(adj.x.size());
  w.upper.resize(adj.x.size());
  for (std::size_t v = 0; v < adj.x.size(); ++v) {
    w.lower[v] = -adj.x[v] * adj.sigma_lower[v];
    w.upper[v] = -adj.x[v] * adj.sigma_upper[v];
  }
  return w;
}

// |x| for sorting, -1 for a value that is not a number (a model pass that gave none), so the
// order stays a strict weak one and such values come last.
double sortMagnitude(double x) {
  return std::isfinite(x) ? std::abs(x) : -1.0;
}

double effectOfOnePercent(const ParameterSensitivity& s) {
  return s.seconds_per_percent ? sortMagnitude(*s.seconds_per_percent) : -1.0;
}

}  // namespace

std::vector<std::string> physicalVehicleKeys() {
  std::vector<std::string> keys;
  for (const VehicleField& f : vehicleFields()) {
    if (!isControllerWeight(f.path)) keys.push_back(f.path);
  }
  return keys;
}

LtoSensitivities lapTimeSensitivities(const VehicleParams& file_vehicle, const LtoOptions& options,
                                      const LtoGrid& grid, const std::vector<double>& z,
                                      const LtoMultipliers& multipliers, BlockChainKkt* analysed) {
  const auto start = std::chrono::steady_clock::now();
  if (z.size() != static_cast<std::size_t>(grid.pointCount()) * kStageVars) {
    throw std::invalid_argument("lapTimeSensitivities: solution does not match the grid");
  }
  const VehicleParams vehicle = ltoVehicle(file_vehicle, options);
  const TermWeights lagrangian = lagrangianWeights(vehicle, grid, multipliers);
  const std::optional<RegularizationAdjoint> adjoint =
      regularizationAdjoint(vehicle, grid, ltoSpeedLimit(vehicle, options), z, multipliers,
                            options.energy_per_lap_kwh, analysed);
  const std::optional<TermWeights> adjoint_weights =
      adjoint ? std::optional<TermWeights>(adjointWeights(vehicle, grid, *adjoint)) : std::nullopt;
  const PointTermEvaluator evaluator(options, grid, z, adjoint ? &adjoint->x : nullptr);
  // One pass per parameter; a second, along w_x, only where the model's outputs moved (a
  // parameter that moves bounds only has no term along w_x).
  std::vector<PointTerms> nominal;
  std::vector<PointTerms> nominal_along;
  std::vector<PointTerms> plus;
  std::vector<PointTerms> plus_along;
  evaluator.evaluate(file_vehicle, false, nominal);
  if (adjoint) evaluator.evaluate(file_vehicle, true, nominal_along);
  LtoSensitivities result;
  result.regularization_removed = adjoint.has_value();
  if (adjoint) {
    result.adjoint_delta_x = adjoint->delta_x;
    result.adjoint_delta_c = adjoint->delta_c;
    result.adjoint_refinements = adjoint->refinements;
    result.adjoint_residual = adjoint->residual;
  }
  if (adjoint && adjoint->lap_rows == 1) {
    // dJ*/du = -lambda_E for the budget u; R's share: dR*/du = -w^T dF/du, and u enters F only
    // through the budget slack's barrier term -Sigma_s u, so dR*/du = w_s Sigma_s.
    result.lap_seconds_per_kwh =
        -multipliers.energy - adjoint->slack.back() * adjoint->sigma_slack.back();
  }
  for (const VehicleField& field : vehicleFields()) {
    if (isControllerWeight(field.path)) continue;
    VehicleParams car = file_vehicle;
    const double value = field.member(car);
    const double h = value != 0.0 ? kRelativeStep * std::abs(value) : kStepAtZero;
    field.member(car) = value + h;
    evaluator.evaluate(car, false, plus);
    const Difference d = formDifference(grid, lagrangian, Part::Value, plus, nominal);
    if (!d.any) {
      result.not_in_model.push_back(field.path);
      continue;
    }
    ParameterSensitivity s;
    s.key = field.path;
    s.unit = field.unit;
    s.value = value;
    s.objective_seconds_per_unit = d.value / h;
    // dT/dp = dJ/dp - dR/dp: dR/dp = dR/dp at fixed z + grad R dz/dp, the latter
    // -d(w^T F)/dp.
    double regularization = 0.0;
    if (adjoint_weights) {
      double w_f = formDifference(grid, *adjoint_weights, Part::Value, plus, nominal).value;
      if (d.model) {
        evaluator.evaluate(car, true, plus_along);
        w_f += formDifference(grid, lagrangian, Part::Direction, plus_along, nominal_along).value;
      }
      regularization = (regularizationDifference(grid, plus, nominal) - w_f) / h;
    }
    s.seconds_per_unit = s.objective_seconds_per_unit - regularization;
    if (value != 0.0) s.seconds_per_percent = s.seconds_per_unit * value / 100.0;
    result.parameters.push_back(std::move(s));
  }
  std::stable_sort(result.parameters.begin(), result.parameters.end(),
                   [](const ParameterSensitivity& a, const ParameterSensitivity& b) {
                     const double ea = effectOfOnePercent(a);
                     const double eb = effectOfOnePercent(b);
                     if (ea != eb) return ea > eb;
                     return sortMagnitude(a.seconds_per_unit) > sortMagnitude(b.seconds_per_unit);
                   });
  result.computed = true;
  result.compute_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace pitwall
