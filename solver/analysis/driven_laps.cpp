#include "solver/analysis/driven_laps.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

#include "solver/sim/lap_timer.hpp"

namespace pitwall {

namespace {

// d(values)/dt by central differences (one-sided at the ends).
double rate(const std::vector<SimLogRow>& rows, std::size_t i, double SimLogRow::*member) {
  const std::size_t a = i == 0 ? 0 : i - 1;
  const std::size_t b = i + 1 == rows.size() ? i : i + 1;
  return (rows[b].*member - rows[a].*member) / (rows[b].time - rows[a].time);
}

LapSample sampleOf(const std::vector<SimLogRow>& rows, std::size_t i, double line_s,
                   double unwrapped_s, double lap_start) {
  const SimLogRow& r = rows[i];
  LapSample p;
  p.s_m = unwrapped_s - line_s;
  p.time_s = r.time - lap_start;
  p.vx = r.vx;
  p.vy = r.vy;
  p.r = r.r;
  p.delta = r.delta;
  p.T = r.T;
  p.n = r.n;
  p.ax = rate(rows, i, &SimLogRow::vx) - r.vy * r.r;
  p.ay = rate(rows, i, &SimLogRow::vy) + r.vx * r.r;
  p.solve_time_ms = r.solve_time_ms;
  p.x = r.x;
  p.y = r.y;
  return p;
}

}  // namespace

LapProfile DrivenLap::profile(double length_m) const {
  if (!complete) {
    throw std::invalid_argument("lap " + std::to_string(number) + " did not finish");
  }
  LapProfile lap;
  lap.lap_time_s = lap_time_s;
  for (const LapSample& p : samples) {
    if (!(p.s_m > 0.0 && p.s_m < length_m && p.time_s > 0.0 && p.time_s < lap_time_s)) continue;
    // A car that rolls back a little (a spin, a standing start) keeps its first pass only.
    if (!lap.s.empty() && (p.s_m <= lap.s.back() || p.time_s <= lap.time.back())) continue;
    lap.s.push_back(p.s_m);
    lap.time.push_back(p.time_s);
    lap.vx.push_back(p.vx);
  }
  if (lap.s.size() < 2) {
    throw std::invalid_argument("lap " + std::to_string(number) + " has fewer than 2 samples");
  }
  return lap;
}

std::vector<DrivenLap> splitDrivenLaps(const DrivenLog& log, double length_m) {
  if (!(length_m > 0.0)) throw std::invalid_argument("track length must be positive");
  const std::vector<SimLogRow>& rows = log.rows;
  std::vector<double> unwrapped(rows.size());
  unwrapped[0] = rows[0].s;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    double step = rows[i].s - rows[i - 1].s;
    if (step < -0.5 * length_m) step += length_m;
    if (step > 0.5 * length_m) step -= length_m;
    unwrapped[i] = unwrapped[i - 1] + step;
  }
  // The simulator's own lap timer decides where laps begin and end.
  LapTimer timer(length_m, unwrapped[0], rows[0].time);
  std::vector<DrivenLap> laps;
  if (timer.timing()) laps.push_back({1, rows[0].time, 0.0, false, {}});
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i > 0) {
      const bool was_timing = timer.timing();
      const std::optional<double> lap =
          timer.update(rows[i - 1].time, unwrapped[i - 1], rows[i].time, unwrapped[i]);
      if (lap) {
        laps.back().lap_time_s = *lap;
        laps.back().complete = true;
      }
      if (lap || (!was_timing && timer.timing())) {
        laps.push_back({static_cast<int>(laps.size()) + 1, timer.lapStartTime(), 0.0, false, {}});
      }
    }
    if (!laps.empty()) {
      laps.back().samples.push_back(
          sampleOf(rows, i, timer.lapStartS(), unwrapped[i], laps.back().start_time_s));
    }
  }
  if (!laps.empty() && !laps.back().complete) {
    DrivenLap& last = laps.back();
    if (last.samples.size() < 2) {
      laps.pop_back();
    } else {
      last.lap_time_s = last.samples.back().time_s;
    }
  }
  return laps;
}

}  // namespace pitwall
