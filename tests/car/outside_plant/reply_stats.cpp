#include "tests/car/outside_plant/reply_stats.hpp"

#include <algorithm>
#include <cmath>

namespace outside {
namespace {

double secondDifferenceRms(const std::vector<double>& c) {
  if (c.size() < 3) return 0.0;
  double sum = 0.0;
  for (std::size_t k = 1; k + 1 < c.size(); ++k) {
    const double d = c[k + 1] - 2.0 * c[k] + c[k - 1];
    sum += d * d;
  }
  return std::sqrt(sum / static_cast<double>(c.size() - 2));
}

double firstDifferenceRms(const std::vector<double>& c) {
  if (c.size() < 2) return 0.0;
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < c.size(); ++k) sum += (c[k + 1] - c[k]) * (c[k + 1] - c[k]);
  return std::sqrt(sum / static_cast<double>(c.size() - 1));
}

nlohmann::ordered_json summary(std::vector<double> v) {
  nlohmann::ordered_json j;
  if (v.empty()) return j;
  const double first = v.front();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  j["first"] = first;
  j["median"] = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  j["p99"] =
      v[std::min(n - 1, static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n))) - 1)];
  j["max"] = v.back();
  j["over_2ms"] = std::count_if(v.begin(), v.end(), [](double x) { return x > 2.0; });
  return j;
}

}  // namespace

void ReplyStats::add(const Command& c, const std::string& mode, double solve_ms, double reply_ms) {
  const long index = static_cast<long>(delta_cmd_.size());
  delta_cmd_.push_back(c.delta_cmd);
  T_cmd_.push_back(c.T_cmd);
  solve_ms_.push_back(solve_ms);
  reply_ms_.push_back(reply_ms);
  if (mode == "mpc") {
    ++mpc_;
  } else if (mode == "fallback") {
    ++fallback_;
    if (first_fallback_ < 0) first_fallback_ = index;
    last_fallback_ = index;
  } else if (mode == "stop") {
    ++stop_;
  } else {
    ++other_;
  }
}

double ReplyStats::steeringZigzag() const {
  return secondDifferenceRms(delta_cmd_);
}
double ReplyStats::throttleZigzag() const {
  return secondDifferenceRms(T_cmd_);
}

void ReplyStats::write(nlohmann::ordered_json& out) const {
  out["commands"] = delta_cmd_.size();
  out["modes"] = {{"mpc", mpc_}, {"fallback", fallback_}, {"stop", stop_}, {"other", other_}};
  out["first_fallback_step"] =
      first_fallback_ < 0 ? nlohmann::json() : nlohmann::json(first_fallback_);
  out["last_fallback_step"] =
      last_fallback_ < 0 ? nlohmann::json() : nlohmann::json(last_fallback_);
  out["steering_zigzag_rad"] = steeringZigzag();
  out["steering_step_rms_rad"] = firstDifferenceRms(delta_cmd_);
  out["throttle_zigzag"] = throttleZigzag();
  out["throttle_step_rms"] = firstDifferenceRms(T_cmd_);
  out["reply_ms"] = summary(reply_ms_);
  out["solve_ms"] = summary(solve_ms_);
}

}  // namespace outside
