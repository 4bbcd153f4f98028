#include "solver/sim/sim_report.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <utility>

namespace pitwall {
namespace {

nlohmann::json finiteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

}  // namespace

SolveTimeStats solveTimeStats(const std::vector<SimLogRow>& log) {
  std::vector<double> ms;
  ms.reserve(log.size());
  for (const SimLogRow& row : log) ms.push_back(row.solve_time_ms);
  return summarizeSolveTimes(std::move(ms));
}

int deadlineMisses(const std::vector<SimLogRow>& log, double control_period_s) {
  const double deadline_ms = 1e3 * control_period_s;
  return static_cast<int>(std::count_if(log.begin(), log.end(), [&](const SimLogRow& row) {
    return row.solve_time_ms > deadline_ms;
  }));
}

void writeSimLogCsv(std::ostream& out, const SimResult& result) {
  out << "time_s,s_m,n_m,mu_rad,vx_mps,vy_mps,r_radps,delta_rad,T,steer_rate_radps,"
         "throttle_rate_ps,solve_time_ms,qp_iterations,max_slack,x_m,y_m\n";
  const auto precision = out.precision();
  out << std::setprecision(9);
  for (const SimLogRow& r : result.log) {
    out << r.time << ',' << r.s << ',' << r.n << ',' << r.mu << ',' << r.vx << ',' << r.vy << ','
        << r.r << ',' << r.delta << ',' << r.T << ',' << r.steer_rate << ',' << r.throttle_rate
        << ',' << r.solve_time_ms << ',' << r.qp_iterations << ',' << r.max_slack << ',' << r.x
        << ',' << r.y << '\n';
  }
  out.precision(precision);
}

nlohmann::json simSummaryJson(const SimResult& result, double control_period_s) {
  const SolveTimeStats stats = solveTimeStats(result.log);
  nlohmann::json j;
  j["status"] = toString(result.status);
  j["plant"] = toString(result.plant);
  j["message"] = result.message;
  nlohmann::json laps = nlohmann::json::array();
  for (double lap : result.lap_times_s) laps.push_back(finiteOrNull(lap));
  j["lap_times_s"] = std::move(laps);
  j["laps_completed"] = result.lap_times_s.size();
  j["solve_ms"] = {{"median", finiteOrNull(stats.median_ms)},
                   {"p99", finiteOrNull(stats.p99_ms)},
                   {"max", finiteOrNull(stats.max_ms)}};
  j["deadline_misses"] = deadlineMisses(result.log, control_period_s);
  j["max_track_violation_m"] = finiteOrNull(result.max_track_violation_m);
  j["steps"] = result.steps;
  j["sim_time_s"] = finiteOrNull(result.sim_time_s);
  j["wall_time_s"] = finiteOrNull(result.wall_time_s);
  if (result.learnt_grip) j["learnt_grip"] = learntGripJson(*result.learnt_grip);
  if (result.off_track) {
    const OffTrackEvent& e = *result.off_track;
    j["off_track"] = {{"time_s", finiteOrNull(e.time)},
                      {"s_m", finiteOrNull(e.s)},
                      {"x_m", finiteOrNull(e.x)},
                      {"y_m", finiteOrNull(e.y)},
                      {"violation_m", finiteOrNull(e.violation_m)},
                      {"side", e.left ? "left" : "right"}};
  }
  return j;
}

nlohmann::json learntGripJson(const SimResult::LearntGrip& grip) {
  return {{"planned_grip_scale", finiteOrNull(grip.planned_grip_scale)},
          {"estimate", finiteOrNull(grip.estimate)},
          {"information", finiteOrNull(grip.information)},
          {"samples", grip.samples},
          {"determined", grip.determined}};
}

}  // namespace pitwall
