#include "api/frontier_options.hpp"

#include <cmath>
#include <string>

#include "api/job_option_table.hpp"
#include "api/json_body.hpp"
#include "api/problem.hpp"
#include "api/sweep_options.hpp"
#include "solver/lto/lap_energy.hpp"

namespace pitwall::api {

namespace {

using nlohmann::json;

struct EnergyRange {
  double from = 0.0;
  double to = 0.0;
  int points = 0;
};

EnergyRange energyRange(const json& options) {
  const std::string field = "options.energy";
  const auto it = options.find("energy");
  if (it == options.end() || !it->is_object()) {
    throw invalidField(field,
                       "required: the budgets {\"from\": 0.04, \"to\": 0.07, \"points\": "
                       "11} [kWh per lap]");
  }
  // The budget option's own range, so a refusal names the frontier's field.
  const JobOption& budget = *findJobOption("lto", kFrontierParameter);
  FieldReader in(*it, field);
  const auto from = in.number("from", budget.min, budget.max);
  const auto to = in.number("to", budget.min, budget.max);
  const auto points = in.integer("points", 2, kMaxFrontierPoints);
  in.rejectUnknown();
  if (!from) throw invalidField(field + ".from", "required: the least budget [kWh per lap]");
  if (!to) throw invalidField(field + ".to", "required: the largest budget [kWh per lap]");
  if (!points) {
    throw invalidField(field + ".points", "required: the number of budgets, 2 to " +
                                              std::to_string(kMaxFrontierPoints));
  }
  if (!(*from > 0.0)) throw invalidField(field + ".from", "must be a positive budget");
  if (!(*to > *from)) {
    throw invalidField(field + ".to", "the budgets must rise: to (" + kwhText(*to) +
                                          ") must exceed from (" + kwhText(*from) + ")");
  }
  return {*from, *to, static_cast<int>(*points)};
}

}  // namespace

json normalizeFrontierOptions(const json& options, const VehicleParams& vehicle,
                              const WorkerBounds& bounds, std::optional<double> shortest_path_m) {
  if (!options.is_object()) throw invalidField("options", "must be an object");
  for (const char* own : {"params", kFrontierParameter}) {
    if (options.contains(own)) {
      throw invalidField(std::string("options.") + own,
                         "a frontier sweeps the energy budget itself: give options.energy "
                         "{from, to, points}");
    }
  }
  const EnergyRange range = energyRange(options);
  if (shortest_path_m) {
    const double least = minimumLapEnergyKwh(vehicle, *shortest_path_m);
    if (range.from < least) {
      throw ApiError(400, "budget_below_least", "Energy budget no lap can keep",
                     "options.energy.from: " + budgetBelowLeastText(range.from, least),
                     json{{"field", "options.energy.from"}, {"least_kwh", least}});
    }
  }
  json sweep = options;
  sweep.erase("energy");
  sweep["params"] = json::array({{{"name", kFrontierParameter},
                                  {"from", range.from},
                                  {"to", range.to},
                                  {"points", range.points}}});
  return normalizeSweepOptions(sweep, vehicle, bounds);
}

}  // namespace pitwall::api
