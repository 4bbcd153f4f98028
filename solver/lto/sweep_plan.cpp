#include "solver/lto/sweep_plan.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace pitwall {

namespace {

double number(const std::string& text, const std::string& spec, const char* what) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno != 0 || !std::isfinite(v)) {
    throw std::invalid_argument("'" + spec + "': the " + what + " '" + text +
                                "' is not a finite number (write KEY=FROM:TO:POINTS)");
  }
  return v;
}

}  // namespace

std::vector<double> linspace(double a, double b, int n) {
  if (n < 1) throw std::invalid_argument("a linspace needs at least one point");
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[i] = n == 1 ? a : a + (b - a) * i / (n - 1);
  if (n > 1) v.back() = b;  // exactly the end the user wrote
  return v;
}

SweepAxis parseSweepAxis(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::invalid_argument("'" + spec + "': write KEY=FROM:TO:POINTS (mass_kg=150:250:11)");
  }
  SweepAxis axis;
  axis.key = spec.substr(0, eq);
  const std::string range = spec.substr(eq + 1);
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (std::size_t colon; (colon = range.find(':', from)) != std::string::npos; from = colon + 1) {
    parts.push_back(range.substr(from, colon - from));
  }
  parts.push_back(range.substr(from));
  if (parts.size() == 1) {
    axis.values = {number(parts[0], spec, "value")};
    return axis;
  }
  if (parts.size() != 3) {
    throw std::invalid_argument("'" + spec + "': write KEY=FROM:TO:POINTS (mass_kg=150:250:11)");
  }
  const double a = number(parts[0], spec, "start");
  const double b = number(parts[1], spec, "end");
  const double n = number(parts[2], spec, "number of points");
  if (n < 1 || n != std::floor(n) || n > 1e6) {
    throw std::invalid_argument("'" + spec + "': the number of points must be a whole number >= 1");
  }
  axis.values = linspace(a, b, static_cast<int>(n));
  return axis;
}

std::vector<int> snakeOrder(const std::vector<int>& sizes) {
  if (sizes.empty() || sizes.size() > 2) throw std::invalid_argument("a sweep has 1 or 2 axes");
  const int n0 = sizes[0];
  const int n1 = sizes.size() == 2 ? sizes[1] : 1;
  std::vector<int> order;
  order.reserve(static_cast<std::size_t>(n0) * n1);
  for (int i0 = 0; i0 < n0; ++i0) {
    for (int j = 0; j < n1; ++j) order.push_back(i0 * n1 + (i0 % 2 == 0 ? j : n1 - 1 - j));
  }
  return order;
}

std::vector<std::vector<int>> sweepChains(const std::vector<int>& sizes) {
  const std::vector<int> order = snakeOrder(sizes);
  const int points = static_cast<int>(order.size());
  const int chains = (points + kMaxPointsPerChain - 1) / kMaxPointsPerChain;
  std::vector<std::vector<int>> out;
  int next = 0;
  for (int c = 0; c < chains; ++c) {
    // The first (points mod chains) chains take one point more.
    const int length = points / chains + (c < points % chains ? 1 : 0);
    out.emplace_back(order.begin() + next, order.begin() + next + length);
    next += length;
  }
  return out;
}

std::vector<double> pointValues(const std::vector<SweepAxis>& axes, int point) {
  if (axes.size() == 1) return {axes[0].values.at(static_cast<std::size_t>(point))};
  const int n1 = static_cast<int>(axes[1].values.size());
  return {axes[0].values.at(static_cast<std::size_t>(point / n1)),
          axes[1].values.at(static_cast<std::size_t>(point % n1))};
}

}  // namespace pitwall
