#include "api/lap_analysis_json.hpp"

#include <algorithm>
#include <cmath>

#include "api/sector_json.hpp"
#include "solver/analysis/friction_envelope.hpp"
#include "solver/raceline/race_line_comparison.hpp"

namespace pitwall::api {

namespace {

using nlohmann::json;

// The period the sim's controller has: a solve longer than it missed its deadline.
constexpr double kControlPeriodMs = 25.0;

json channel(const DrivenLap& lap, double LapSample::*member) {
  json values = json::array();
  for (const LapSample& p : lap.samples) values.push_back(p.*member);
  return values;
}

json channelsJson(const DrivenLap& lap, bool solve_time) {
  json c = {
      {"s_m", channel(lap, &LapSample::s_m)},    {"time_s", channel(lap, &LapSample::time_s)},
      {"vx_mps", channel(lap, &LapSample::vx)},  {"delta_rad", channel(lap, &LapSample::delta)},
      {"throttle", channel(lap, &LapSample::T)}, {"n_m", channel(lap, &LapSample::n)},
      {"ax_mps2", channel(lap, &LapSample::ax)}, {"ay_mps2", channel(lap, &LapSample::ay)},
      {"x_m", channel(lap, &LapSample::x)},      {"y_m", channel(lap, &LapSample::y)}};
  if (solve_time) c["solve_time_ms"] = channel(lap, &LapSample::solve_time_ms);
  return c;
}

json lapSummaryJson(const DrivenLap& lap, const DrivenLap& plan, bool solve_time) {
  json j = {{"lap", lap.number}, {"lap_time_s", lap.lap_time_s}, {"complete", lap.complete}};
  if (lap.complete) {
    j["gap_to_plan_s"] = lap.lap_time_s - plan.lap_time_s;
    j["gap_to_plan_pct"] = 100.0 * (lap.lap_time_s - plan.lap_time_s) / plan.lap_time_s;
  }
  if (solve_time) {
    int misses = 0;
    double worst = 0.0;
    for (const LapSample& p : lap.samples) {
      misses += p.solve_time_ms > kControlPeriodMs ? 1 : 0;
      worst = std::max(worst, p.solve_time_ms);
    }
    j["deadline_misses"] = misses;
    j["solve_ms_max"] = worst;
  }
  double edge = 0.0;
  for (const LapSample& p : lap.samples) edge = std::max(edge, std::abs(p.n));
  j["max_abs_n_m"] = edge;
  return j;
}

// What the run's summary says (the sim JSON), as far as the analysis shows it.
json runSummaryJson(const JobLaps& laps) {
  json s = json::object();
  if (laps.result.is_object()) {
    for (const char* key :
         {"status", "message", "plant", "lap_times_s", "lto_lap_time_s", "deadline_misses",
          "max_track_violation_m", "solve_ms", "qp_kernel", "off_track", "lap_time_s", "objective",
          "iterations", "scheme", "nodes", "refinements", "max_path_accel_excess"}) {
      if (laps.result.contains(key)) s[key] = laps.result.at(key);
    }
  }
  s["plan_lap_time_s"] = laps.plan.lap_time_s;
  return s;
}

}  // namespace

json ggJson(const DrivenLap& lap, const VehicleParams& vehicle) {
  json envelopes = json::array();
  double v_min = 1e300, v_max = 0.0;
  for (const LapSample& p : lap.samples) {
    v_min = std::min(v_min, p.vx);
    v_max = std::max(v_max, p.vx);
  }
  for (const double v : envelopeSpeeds(v_min, v_max)) {
    const FrictionEnvelope e = frictionEnvelope(vehicle, v);
    envelopes.push_back({{"vx_mps", v},
                         {"ax_mps2", e.ax_mps2},
                         {"ay_mps2", e.ay_mps2},
                         {"max_ay_mps2", e.max_ay_mps2},
                         {"min_ax_mps2", e.min_ax_mps2},
                         {"max_ax_mps2", e.max_ax_mps2}});
  }
  return {{"points",
           {{"ax_mps2", channel(lap, &LapSample::ax)},
            {"ay_mps2", channel(lap, &LapSample::ay)},
            {"vx_mps", channel(lap, &LapSample::vx)}}},
          {"envelopes", std::move(envelopes)}};
}

json lapAnalysisJson(const JobLaps& laps, std::size_t lap_index, const SectorChoice& sectors,
                     const VehicleParams& vehicle) {
  const DrivenLap& lap = laps.laps.at(lap_index);
  const bool is_plan = laps.kind == "lto";
  json body = {{"kind", laps.kind},
               {"job_id", laps.job ? json(laps.job->id) : json()},
               {"track_id", laps.track_id},
               {"vehicle_id", laps.vehicle_id},
               {"plan_job_id", laps.plan_job.id},
               {"track_length_m", laps.track_length_m},
               {"lap", lap.number}};
  json list = json::array();
  for (const DrivenLap& l : laps.laps)
    list.push_back(lapSummaryJson(l, laps.plan, laps.has_solve_time));
  body["laps"] = std::move(list);
  body["summary"] = runSummaryJson(laps);
  body["channels"] = channelsJson(lap, laps.has_solve_time);
  body["gg"] = ggJson(lap, vehicle);
  if (!is_plan) body["plan"] = channelsJson(laps.plan, false);

  json section = sectorChoiceJson(sectors);
  json items = json::array();
  if (lap.complete) {
    const double length = laps.track_length_m;
    // The lap (B) against its plan (A): for the plan itself, the same lap twice.
    const RaceLineComparison c = compareRaceLines(
        laps.plan.profile(length), lap.profile(length), length,
        {std::clamp(static_cast<int>(lap.samples.size()), 100, 2000), sectors.sectors});
    if (!is_plan) body["delta_to_plan"] = {{"s_m", c.s}, {"delta_t_s", c.delta_t}};
    for (const SectorDelta& d : c.sectors) {
      json item = sectorJson(d.sector);
      const json time = sectorTimeJson(d.b);
      item.update(time);
      if (!is_plan) {
        item["plan"] = sectorTimeJson(d.a);
        item["delta_s"] = d.delta_s;
      }
      items.push_back(std::move(item));
    }
  } else {
    for (const Sector& s : sectors.sectors) items.push_back(sectorJson(s));
  }
  section["items"] = std::move(items);
  body["sectors"] = std::move(section);
  return body;
}

}  // namespace pitwall::api
