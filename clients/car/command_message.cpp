#include "clients/car/command_message.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pitwall::car {
namespace {

// Appends a number (%.9g, enough for every actuator) or null; returns false if out of space.
bool appendNumber(char* buf, std::size_t size, std::size_t& pos, const char* key, double value) {
  if (value == 0.0) value = 0.0;  // no "-0" on the wire
  const int n = std::isfinite(value)
                    ? std::snprintf(buf + pos, size - pos, ",\"%s\":%.9g", key, value)
                    : std::snprintf(buf + pos, size - pos, ",\"%s\":null", key);
  if (n < 0 || static_cast<std::size_t>(n) >= size - pos) return false;
  pos += static_cast<std::size_t>(n);
  return true;
}

}  // namespace

const char* toString(CommandMode mode) {
  switch (mode) {
    case CommandMode::Mpc: return "mpc";
    case CommandMode::Fallback: return "fallback";
    case CommandMode::Stop: return "stop";
  }
  return "stop";
}

void setCommand(const VehicleParams& v, const Input& rates, double delta_target, double T_target,
                Command& c) {
  c.steer_rate = std::clamp(rates.steer_rate, -v.steering_rate_max, v.steering_rate_max);
  c.throttle_rate = std::clamp(rates.throttle_rate, -v.throttle_rate_max, v.throttle_rate_max);
  c.delta_cmd = std::clamp(delta_target, -v.steering_max, v.steering_max);
  c.T_cmd = std::clamp(T_target, v.throttle_min, v.throttle_max);
}

void integrateCommand(const VehicleParams& v, double delta, double T, const Input& rates,
                      double dt, Command& c) {
  const double steer = std::clamp(rates.steer_rate, -v.steering_rate_max, v.steering_rate_max);
  const double throttle =
      std::clamp(rates.throttle_rate, -v.throttle_rate_max, v.throttle_rate_max);
  setCommand(v, rates, delta + dt * steer, T + dt * throttle, c);
}

Input stopRates(const VehicleParams& v, double delta, double T, double dt) {
  return {std::clamp(-delta / dt, -v.steering_rate_max, v.steering_rate_max),
          std::clamp((v.throttle_min - T) / dt, -v.throttle_rate_max, v.throttle_rate_max)};
}

std::size_t formatCommand(const Command& c, char* buf, std::size_t size) {
  if (size == 0) return 0;
  std::size_t pos = 0;
  const int head = c.has_time && std::isfinite(c.t)
                       ? std::snprintf(buf, size, "{\"t\":%.9g", c.t)
                       : std::snprintf(buf, size, "{\"t\":null");
  if (head < 0 || static_cast<std::size_t>(head) >= size) return 0;
  pos = static_cast<std::size_t>(head);
  int n = std::snprintf(buf + pos, size - pos, ",\"seq\":%lld", c.seq);
  if (n < 0 || static_cast<std::size_t>(n) >= size - pos) return 0;
  pos += static_cast<std::size_t>(n);
  if (!appendNumber(buf, size, pos, "delta_cmd", c.delta_cmd) ||
      !appendNumber(buf, size, pos, "T_cmd", c.T_cmd) ||
      !appendNumber(buf, size, pos, "steer_rate", c.steer_rate) ||
      !appendNumber(buf, size, pos, "throttle_rate", c.throttle_rate)) {
    return 0;
  }
  n = std::snprintf(buf + pos, size - pos, ",\"ok\":%s,\"mode\":\"%s\"", c.ok ? "true" : "false",
                    toString(c.mode));
  if (n < 0 || static_cast<std::size_t>(n) >= size - pos) return 0;
  pos += static_cast<std::size_t>(n);
  if (!appendNumber(buf, size, pos, "solve_ms", c.solve_ms)) return 0;
  n = std::snprintf(buf + pos, size - pos, ",\"qp_iterations\":%d}\n", c.qp_iterations);
  if (n < 0 || static_cast<std::size_t>(n) >= size - pos) return 0;
  return pos + static_cast<std::size_t>(n);
}

std::string formatCommand(const Command& c) {
  char buf[kCommandBufferBytes];
  const std::size_t n = formatCommand(c, buf, sizeof buf);
  return std::string(buf, n);
}

}  // namespace pitwall::car
