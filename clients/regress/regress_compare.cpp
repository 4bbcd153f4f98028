#include "clients/regress/regress_compare.hpp"

#include <algorithm>
#include <cstdio>

namespace pitwall::regress {

namespace {

std::string format(const char* fmt, double a, double b = 0, double c = 0, double d = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), fmt, a, b, c, d);
  return buffer;
}

}  // namespace

double lapTimeAllowance(double base_lap_s, const Tolerances& tol) {
  return std::max(tol.lap_time_rel * base_lap_s, tol.lap_time_abs_s);
}

std::vector<std::string> failuresOf(const CaseResult& cur, const CaseResult& base,
                                    const Tolerances& tol) {
  std::vector<std::string> out;
  if (!cur.lap_time_s) {
    out.push_back("not solved (" + cur.status + (cur.error.empty() ? "" : ": " + cur.error) + ")" +
                  (base.lap_time_s
                       ? format("; the baseline solved it in %.3f s of lap time", *base.lap_time_s)
                       : std::string()));
    return out;
  }
  if (base.lap_time_s) {
    const double delta = *cur.lap_time_s - *base.lap_time_s;
    const double allowed = lapTimeAllowance(*base.lap_time_s, tol);
    if (delta > allowed) {
      out.push_back(format("lap time %.3f s vs baseline %.3f s: %+.3f s (%+.2f%%)", *cur.lap_time_s,
                           *base.lap_time_s, delta, 100.0 * delta / *base.lap_time_s) +
                    format(", tolerance +%.3f s", allowed));
    }
  }
  if (cur.solve_time_s && base.solve_time_s) {
    const double allowed = tol.solve_time_factor * *base.solve_time_s + tol.solve_time_abs_s;
    if (*cur.solve_time_s > allowed) {
      out.push_back(format("solve time %.2f s vs baseline %.2f s: %.1fx, tolerance %.2f s",
                           *cur.solve_time_s, *base.solve_time_s,
                           *cur.solve_time_s / std::max(1e-9, *base.solve_time_s), allowed));
    }
  }
  if (cur.max_path_accel_excess) {
    const double limit =
        base.max_path_accel_excess
            ? std::min(*base.max_path_accel_excess + tol.path_accel_excess_abs,
                       std::max(*base.max_path_accel_excess, tol.path_accel_excess_max))
            : tol.path_accel_excess_max;
    if (*cur.max_path_accel_excess > limit) {
      out.push_back(
          format("race line asks for %.1f%% of the grip more than the model gives "
                 "(max_path_accel_excess %.4f, limit %.4f)",
                 100.0 * *cur.max_path_accel_excess, *cur.max_path_accel_excess, limit));
    }
  }
  if (base.sim_lap_time_s) {
    if (!cur.sim_lap_time_s) {
      out.push_back(
          format("closed-loop lap not completed (baseline %.3f s)", *base.sim_lap_time_s) +
          (cur.error.empty() ? "" : ": " + cur.error));
    } else {
      const double delta = *cur.sim_lap_time_s - *base.sim_lap_time_s;
      const double allowed = lapTimeAllowance(*base.sim_lap_time_s, tol);
      if (delta > allowed) {
        out.push_back(
            format("closed-loop lap %.3f s vs baseline %.3f s: %+.3f s, tolerance +%.3f s",
                   *cur.sim_lap_time_s, *base.sim_lap_time_s, delta, allowed));
      }
    }
  }
  return out;
}

std::vector<Verdict> compare(const Suite& suite, const std::vector<CaseResult>& current,
                             const RunRecord& baseline, const std::vector<RunRecord>& history) {
  std::vector<Verdict> out;
  for (const RegressCase& c : suite.cases) {
    Verdict v;
    v.name = c.name;
    const auto cur = std::find_if(current.begin(), current.end(),
                                  [&](const CaseResult& r) { return r.name == c.name; });
    if (cur == current.end()) {
      v.passed = false;
      v.failures.push_back("no result for this case");
      out.push_back(v);
      continue;
    }
    const auto base = baseline.results.find(c.name);
    if (base == baseline.results.end()) {
      if (!cur->lap_time_s) {
        v.passed = false;
        v.failures.push_back("not solved (" + cur->status + "): " + cur->error);
      } else {
        v.notes.push_back("new case: not in the baseline");
      }
      out.push_back(v);
      continue;
    }
    v.failures = failuresOf(*cur, base->second, c.tolerances);
    v.passed = v.failures.empty();
    // A baseline recorded before the model was recorded was solved with the paper's.
    const std::string base_model = base->second.model.empty() ? "paper" : base->second.model;
    if (!cur->model.empty() && cur->model != base_model) {
      v.notes.push_back("planned with the " + cur->model + " model, the baseline with the " +
                        base_model + " model: re-record the baseline");
    }
    if (cur->lap_time_s && base->second.lap_time_s) {
      const double delta = *cur->lap_time_s - *base->second.lap_time_s;
      const double allowed = lapTimeAllowance(*base->second.lap_time_s, c.tolerances);
      if (delta < -allowed) {
        v.notes.push_back(
            format("faster than the baseline by %.3f s: update the baseline", -delta));
      }
    }
    if (!v.passed) {
      // Walk back through earlier runs while they show the same regression.
      v.since = "this run (the previous run was within tolerance)";
      std::string first_bad;
      for (const RunRecord& run : history) {
        const auto past = run.results.find(c.name);
        if (past == run.results.end()) break;
        if (failuresOf(past->second, base->second, c.tolerances).empty()) break;
        first_bad = run.label + " (" + run.created_at + ")";
      }
      if (!first_bad.empty()) v.since = first_bad;
      if (history.empty()) v.since = "this run (compared with " + baseline.label + ")";
    }
    out.push_back(v);
  }
  return out;
}

}  // namespace pitwall::regress
