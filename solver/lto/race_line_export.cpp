#include "solver/lto/race_line_export.hpp"

#include <cmath>
#include <iomanip>
#include <ostream>
#include <stdexcept>

#include "solver/track/periodic_coordinate.hpp"

namespace pitwall {
namespace {

constexpr double kPi = 3.14159265358979323846;

double tumHeading(double psi) {
  return wrapAngle(psi - 0.5 * kPi);  // TUM: zero along +y
}

double requireFinite(double v, const char* field, size_t index) {
  if (!std::isfinite(v)) {
    throw std::domain_error(std::string("race line field ") + field + " at node " +
                            std::to_string(index) + " is not finite");
  }
  return v;
}

}  // namespace

RaceLineFormat parseRaceLineFormat(const std::string& name) {
  if (name == "tum") return RaceLineFormat::Tum;
  if (name == "csv") return RaceLineFormat::Csv;
  if (name == "json") return RaceLineFormat::Json;
  throw std::invalid_argument("unknown race line format '" + name + "': use tum, csv or json");
}

const char* toString(RaceLineFormat format) {
  switch (format) {
    case RaceLineFormat::Tum:
      return "tum";
    case RaceLineFormat::Csv:
      return "csv";
    case RaceLineFormat::Json:
      return "json";
  }
  return "tum";
}

void writeTumRaceLine(std::ostream& out, const LtoResult& result) {
  const auto& pts = result.points;
  out << "# pitwall LTO race line, lap time " << std::setprecision(6) << result.lap_time_s
      << " s\n# " << corridorComment(result.corridor) << "\n# " << modelComment(result.model)
      << "\n# s_m; x_m; y_m; psi_rad; kappa_radpm; vx_mps; ax_mps2\n";
  out << std::setprecision(12);
  const size_t count = pts.size();
  if (count == 0) return;
  const double length =
      pts.back().s_line + std::hypot(pts.front().x - pts.back().x, pts.front().y - pts.back().y);
  for (size_t i = 0; i <= count; ++i) {
    const RaceLinePoint& p = pts[i % count];
    const double ax = p.tangentialAcceleration();
    const double s = i == count ? length : p.s_line;
    out << requireFinite(s, "s", i) << "; " << requireFinite(p.x, "x", i) << "; "
        << requireFinite(p.y, "y", i) << "; " << tumHeading(p.psi) << "; "
        << requireFinite(p.kappa, "kappa", i) << "; " << requireFinite(p.vx, "vx", i) << "; "
        << requireFinite(ax, "ax", i) << "\n";
  }
}

void writeFullCsvRaceLine(std::ostream& out, const LtoResult& result) {
  out << "s_m,n_m,mu_rad,vx_mps,vy_mps,r_radps,delta_rad,T,steer_rate_radps,throttle_rate_ps,"
         "time_s,x_m,y_m,psi_rad,kappa_radpm,s_line_m,ax_mps2,ay_mps2\n";
  out << std::setprecision(12);
  size_t i = 0;
  for (const RaceLinePoint& p : result.points) {
    const double fields[] = {
        p.s,    p.n, p.mu, p.vx,  p.vy,    p.r,      p.delta, p.T, p.steer_rate, p.throttle_rate,
        p.time, p.x, p.y,  p.psi, p.kappa, p.s_line, p.ax,    p.ay};
    bool first = true;
    for (double f : fields) {
      if (!first) out << ',';
      out << requireFinite(f, "csv", i);
      first = false;
    }
    out << '\n';
    ++i;
  }
}

nlohmann::json sensitivitiesToJson(const LtoSensitivities& s) {
  auto finiteOrNull = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
  };
  nlohmann::json parameters = nlohmann::json::array();
  for (const ParameterSensitivity& p : s.parameters) {
    parameters.push_back(
        {{"key", p.key},
         {"unit", p.unit},
         {"value", finiteOrNull(p.value)},
         {"s_per_unit", finiteOrNull(p.seconds_per_unit)},
         {"s_per_percent",
          p.seconds_per_percent ? finiteOrNull(*p.seconds_per_percent) : nlohmann::json()},
         {"objective_s_per_unit", finiteOrNull(p.objective_seconds_per_unit)}});
  }
  return {{"quantity", "lap_time_s"},
          {"regularization_removed", s.regularization_removed},
          {"adjoint_delta_x", s.adjoint_delta_x},
          {"adjoint_delta_c", s.adjoint_delta_c},
          {"adjoint_refinements", s.adjoint_refinements},
          {"adjoint_residual", s.adjoint_residual},
          {"compute_time_s", s.compute_time_s},
          {"parameters", std::move(parameters)},
          {"not_in_model", s.not_in_model}};
}

nlohmann::json ltoSummaryJson(const LtoResult& r) {
  nlohmann::json j;
  j["status"] = toString(r.status);
  j["ipopt_status"] = r.ipopt_status;
  if (!r.message.empty()) j["message"] = r.message;
  auto finiteOrNull = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
  };
  j["lap_time_s"] = finiteOrNull(r.lap_time_s);
  j["objective"] = finiteOrNull(r.objective);
  j["iterations"] = r.iterations;
  j["solve_time_s"] = r.solve_time_s;
  j["nodes"] = r.nodes;
  j["track_length_m"] = r.track_length_m;
  j["ds_m"] = r.ds_m;
  j["ds_min_m"] = r.ds_min_m;
  j["ds_max_m"] = r.ds_max_m;
  j["refinements"] = r.refinements;
  j["scheme"] = toString(r.scheme);
  j["model"] = toString(r.model);
  j["linear_solver"] = toString(r.linear_solver);
  j["linear_solver_fallbacks"] = r.linear_solver_fallbacks;
  j["collocation_points"] = r.collocation_points;
  j["exported_points"] = r.points.size();
  j["max_path_accel_excess"] = finiteOrNull(r.max_path_accel_excess);
  j["max_path_accel_excess_s_m"] = finiteOrNull(r.max_path_accel_excess_s_m);
  j["max_path_accel_mps2"] = finiteOrNull(r.max_path_accel_mps2);
  j["grip_accel_mps2"] = finiteOrNull(r.grip_accel_mps2);
  j["max_track_violation_m"] = finiteOrNull(r.max_track_violation_m);
  j["corridor"] = corridorToJson(r.corridor);
  j["min_corridor_clearance_m"] = finiteOrNull(r.min_corridor_clearance_m);
  j["max_friction_violation"] = finiteOrNull(r.max_friction_violation);
  j["max_periodicity_error"] = finiteOrNull(r.max_periodicity_error);
  j["max_defect"] = finiteOrNull(r.max_defect);
  j["energy_per_lap_kwh"] = finiteOrNull(r.energy_per_lap_kwh);
  j["max_accumulator_power_kw"] = finiteOrNull(r.max_accumulator_power_kw);
  if (r.energy_budget_kwh) {
    j["energy_budget_kwh"] = *r.energy_budget_kwh;
    j["seconds_per_kwh"] = r.seconds_per_kwh ? finiteOrNull(*r.seconds_per_kwh) : nlohmann::json();
    // Whose derivative it is: the lap time's, or (no adjoint) the objective's, regulariser in it.
    j["seconds_per_kwh_of"] = r.sensitivities.lap_seconds_per_kwh ? "lap_time" : "objective";
  }
  if (r.sensitivities.computed) {
    j["sensitivities"] = sensitivitiesToJson(r.sensitivities);
  } else if (!r.sensitivities.error.empty()) {
    j["sensitivities"] = {{"error", r.sensitivities.error}};
  }
  return j;
}

nlohmann::json raceLineToJson(const LtoResult& result) {
  nlohmann::json j = ltoSummaryJson(result);
  nlohmann::json points = nlohmann::json::array();
  size_t i = 0;
  for (const RaceLinePoint& p : result.points) {
    points.push_back({{"s", requireFinite(p.s, "s", i)},
                      {"n", requireFinite(p.n, "n", i)},
                      {"mu", requireFinite(p.mu, "mu", i)},
                      {"vx", requireFinite(p.vx, "vx", i)},
                      {"vy", requireFinite(p.vy, "vy", i)},
                      {"r", requireFinite(p.r, "r", i)},
                      {"delta", requireFinite(p.delta, "delta", i)},
                      {"T", requireFinite(p.T, "T", i)},
                      {"steer_rate", requireFinite(p.steer_rate, "steer_rate", i)},
                      {"throttle_rate", requireFinite(p.throttle_rate, "throttle_rate", i)},
                      {"time", requireFinite(p.time, "time", i)},
                      {"x", requireFinite(p.x, "x", i)},
                      {"y", requireFinite(p.y, "y", i)},
                      {"psi", requireFinite(p.psi, "psi", i)},
                      {"kappa", requireFinite(p.kappa, "kappa", i)},
                      {"s_line", requireFinite(p.s_line, "s_line", i)},
                      {"ax", requireFinite(p.ax, "ax", i)},
                      {"ay", requireFinite(p.ay, "ay", i)}});
    ++i;
  }
  j["points"] = std::move(points);
  return j;
}

void writeRaceLine(std::ostream& out, const LtoResult& result, RaceLineFormat format) {
  switch (format) {
    case RaceLineFormat::Tum:
      writeTumRaceLine(out, result);
      break;
    case RaceLineFormat::Csv:
      writeFullCsvRaceLine(out, result);
      break;
    case RaceLineFormat::Json:
      out << raceLineToJson(result).dump(1) << '\n';
      break;
  }
}

}  // namespace pitwall
