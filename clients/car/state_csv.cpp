#include "clients/car/state_csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <initializer_list>

namespace pitwall::car {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = line.find(sep, start);
    cells.push_back(trim(line.substr(start, end == std::string_view::npos ? end : end - start)));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return cells;
}

int find(const std::vector<std::string_view>& names, std::string_view name) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

// A column by any of its accepted names (ours, and the simulator's with units).
int findAny(const std::vector<std::string_view>& names, std::initializer_list<std::string_view> any) {
  for (const std::string_view name : any) {
    const int i = find(names, name);
    if (i >= 0) return i;
  }
  return -1;
}

// Accepted column names per kStateFields entry.
const std::initializer_list<std::string_view> kAliases[] = {
    {"t", "time", "time_s"}, {"x", "x_m"},         {"y", "y_m"},
    {"psi", "psi_rad"},      {"vx", "vx_mps"},     {"vy", "vy_mps"},
    {"r", "r_radps"},        {"delta", "delta_rad"}, {"T"}};

double* slot(CarState& s, std::size_t i) {
  double* slots[] = {&s.time, &s.x, &s.y, &s.psi, &s.vx, &s.vy, &s.r, &s.delta, &s.T};
  return slots[i];
}

}  // namespace

std::optional<StateCsv> StateCsv::fromHeader(std::string_view line) {
  line = trim(line);
  if (!line.empty() && line.front() == '#') line = trim(line.substr(1));
  if (line.empty() || line.front() == '{') return std::nullopt;
  StateCsv csv;
  csv.separator_ = line.find(';') != std::string_view::npos ? ';' : ',';
  const auto names = split(line, csv.separator_);
  csv.column_.assign(kStateFields.size(), -1);
  for (std::size_t i = 0; i < kStateFields.size(); ++i) csv.column_[i] = findAny(names, kAliases[i]);
  if (csv.column_[0] < 0 || csv.column_[1] < 0 || csv.column_[2] < 0) return std::nullopt;
  csv.s_column_ = findAny(names, {"s", "s_m"});
  csv.mu_column_ = findAny(names, {"mu", "mu_rad"});
  if (csv.column_[3] < 0 && csv.s_column_ >= 0 && csv.mu_column_ >= 0) csv.derive_psi_ = true;
  for (std::size_t i = 0; i < kStateFields.size(); ++i) {
    if (csv.column_[i] < 0 && !(i == 3 && csv.derive_psi_)) csv.missing_.push_back(kStateFields[i]);
  }
  return csv;
}

StateMessage StateCsv::parse(std::string_view line) const {
  StateMessage m;
  if (trim(line).empty()) {
    m.error = "empty line";
    return m;
  }
  try {
    const auto cells = split(line, separator_);
    const auto read = [&](int column, const char* name, double& out) {
      if (column < 0 || static_cast<std::size_t>(column) >= cells.size() ||
          cells[column].empty()) {
        m.field = name;
        m.error = std::string("column '") + name + "' is missing";
        return false;
      }
      const std::string text(cells[column]);
      errno = 0;
      char* end = nullptr;
      out = std::strtod(text.c_str(), &end);
      if (*end != '\0' || errno == ERANGE) {
        m.field = name;
        m.error = std::string("column '") + name + "' is not a number: '" + text + "'";
        return false;
      }
      return true;
    };
    for (std::size_t i = 0; i < kStateFields.size(); ++i) {
      if (i == 3 && derive_psi_) continue;
      if (!read(column_[i], kStateFields[i], *slot(m.state, i))) {
        m.has_time = i > 0 && std::isfinite(m.state.time);
        return m;
      }
    }
    if (derive_psi_) {
      double s = 0.0;
      double mu = 0.0;
      if (!read(s_column_, "s", s) || !read(mu_column_, "mu", mu)) {
        m.has_time = std::isfinite(m.state.time);
        return m;
      }
      if (!heading_) {
        m.field = "psi";
        m.error = "psi must be derived from s and mu but no reference path is set";
        m.has_time = std::isfinite(m.state.time);
        return m;
      }
      m.state.psi = heading_(s) + mu;
    }
  } catch (const std::exception& e) {
    m.field.clear();
    m.error = std::string("unreadable row: ") + e.what();
    return m;
  }
  validateState(m);
  return m;
}

}  // namespace pitwall::car
