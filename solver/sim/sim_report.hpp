#pragma once

#include <iosfwd>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/sim/sim_result.hpp"

#include "solver/sim/solve_time_stats.hpp"

namespace pitwall {

SolveTimeStats solveTimeStats(const std::vector<SimLogRow>& log);

// Steps whose controller call took longer than the control period.
int deadlineMisses(const std::vector<SimLogRow>& log, double control_period_s);

// One header line, then one row per control step:
// time_s,s_m,n_m,mu_rad,vx_mps,vy_mps,r_radps,delta_rad,T,steer_rate_radps,throttle_rate_ps,
// solve_time_ms,qp_iterations,max_slack,x_m,y_m
void writeSimLogCsv(std::ostream& out, const SimResult& result);

// status, message, lap_times_s, laps_completed, solve_ms {median, p99, max}, deadline_misses,
// max_track_violation_m, steps, sim_time_s, wall_time_s, and off_track {time_s, s_m, x_m, y_m,
// violation_m, side} when the run left the track. Non-finite numbers become null.
nlohmann::json simSummaryJson(const SimResult& result, double control_period_s = 0.025);

// What the grip observer learnt: planned_grip_scale, estimate, information, samples, determined
// (the sim summary's learnt_grip and mpc-curv's grip line at the end of a run).
nlohmann::json learntGripJson(const SimResult::LearntGrip& grip);

}  // namespace pitwall
