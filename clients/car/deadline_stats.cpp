#include "clients/car/deadline_stats.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "solver/sim/solve_time_stats.hpp"

namespace pitwall::car {

DeadlineStats::DeadlineStats(double deadline_ms, std::size_t reserve) : deadline_ms_(deadline_ms) {
  solve_ms_.reserve(reserve);
  counts_.deadline_ms = deadline_ms;
}

void DeadlineStats::add(const Command& c, StopReason reason) {
  ++counts_.steps;
  switch (c.mode) {
    case CommandMode::Mpc:
      ++counts_.mpc;
      break;
    case CommandMode::Fallback:
      ++counts_.fallbacks;
      break;
    case CommandMode::Stop:
      ++counts_.stops;
      break;
  }
  switch (reason) {
    case StopReason::Malformed:
      ++counts_.malformed;
      break;
    case StopReason::Stale:
      ++counts_.stale;
      break;
    case StopReason::ControllerError:
      ++counts_.controller_errors;
      break;
    case StopReason::None:
      break;
  }
  if (c.mode != CommandMode::Stop) {
    ++counts_.solves;
    solve_ms_.push_back(c.solve_ms);
    if (c.solve_ms > deadline_ms_) ++counts_.deadline_misses;
  }
}

DeadlineSummary DeadlineStats::summary() const {
  DeadlineSummary s = counts_;
  if (solve_ms_.empty()) return s;
  const SolveTimeStats t = summarizeSolveTimes(solve_ms_);
  s.median_ms = t.median_ms;
  s.p99_ms = t.p99_ms;
  s.max_ms = t.max_ms;
  return s;
}

std::string DeadlineStats::toJson() const {
  return car::toJson(summary());
}

std::string toJson(const DeadlineSummary& s) {
  const auto opt = [](const std::optional<double>& v) {
    return v && std::isfinite(*v) ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
  };
  nlohmann::ordered_json j;
  j["event"] = "deadline_stats";
  j["steps"] = s.steps;
  j["solves"] = s.solves;
  j["solve_ms"] = {{"median", opt(s.median_ms)}, {"p99", opt(s.p99_ms)}, {"max", opt(s.max_ms)}};
  j["deadline_ms"] = s.deadline_ms;
  j["deadline_misses"] = s.deadline_misses;
  j["mpc"] = s.mpc;
  j["fallbacks"] = s.fallbacks;
  j["stops"] = s.stops;
  j["malformed"] = s.malformed;
  j["stale"] = s.stale;
  j["controller_errors"] = s.controller_errors;
  return j.dump();
}

}  // namespace pitwall::car
