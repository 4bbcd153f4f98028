#include "solver/analysis/driven_log.hpp"

#include <cmath>
#include <cstdlib>
#include <map>

#include "solver/track/delimited_text.hpp"

namespace pitwall {

namespace {

// Where each field of a SimLogRow comes from.
struct Column {
  const char* name;
  double SimLogRow::*member;
};

constexpr Column kColumns[] = {
    {"time_s", &SimLogRow::time},
    {"s_m", &SimLogRow::s},
    {"n_m", &SimLogRow::n},
    {"mu_rad", &SimLogRow::mu},
    {"vx_mps", &SimLogRow::vx},
    {"vy_mps", &SimLogRow::vy},
    {"r_radps", &SimLogRow::r},
    {"delta_rad", &SimLogRow::delta},
    {"T", &SimLogRow::T},
    {"steer_rate_radps", &SimLogRow::steer_rate},
    {"throttle_rate_ps", &SimLogRow::throttle_rate},
    {"solve_time_ms", &SimLogRow::solve_time_ms},
    {"max_slack", &SimLogRow::max_slack},
    {"x_m", &SimLogRow::x},
    {"y_m", &SimLogRow::y},
};

double number(const DelimitedLine& line, std::size_t column, const std::string& name) {
  const std::string text(line.fields[column]);
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value)) {
    throw DrivenLogError("line " + std::to_string(line.number) + ", column " + name + ": " +
                             quotedField(line.fields[column]) + " is not a finite number",
                         line.number);
  }
  return value;
}

}  // namespace

DrivenLog parseDrivenLog(std::string_view csv, std::optional<double> length_m,
                         std::size_t max_rows) {
  const std::vector<DelimitedLine> lines = splitDelimitedLines(csv);
  std::size_t first = 0;
  while (first < lines.size() && lines[first].is_comment) ++first;
  if (first == lines.size()) throw DrivenLogError("the log is empty: no header row");
  const DelimitedLine& header = lines[first];
  std::map<std::string, std::size_t, std::less<>> index;
  for (std::size_t c = 0; c < header.fields.size(); ++c) {
    index.emplace(std::string(header.fields[c]), c);
  }
  for (const char* required : kDrivenLogRequiredColumns) {
    if (!index.count(required)) {
      std::string list;
      for (const char* name : kDrivenLogRequiredColumns)
        list += (list.empty() ? "" : ", ") + std::string(name);
      throw DrivenLogError("line " + std::to_string(header.number) + ": the header has no column " +
                               required + " (a log needs " + list + ")",
                           header.number);
    }
  }
  DrivenLog log;
  log.has_solve_time = index.count("solve_time_ms") > 0;
  log.has_position = index.count("x_m") > 0 && index.count("y_m") > 0;
  const auto qp = index.find("qp_iterations");
  for (std::size_t i = first + 1; i < lines.size(); ++i) {
    const DelimitedLine& line = lines[i];
    if (line.is_comment) continue;
    if (log.rows.size() == max_rows) {
      throw DrivenLogError("more than " + std::to_string(max_rows) + " rows", line.number);
    }
    if (line.fields.size() != header.fields.size()) {
      throw DrivenLogError("line " + std::to_string(line.number) + " has " +
                               std::to_string(line.fields.size()) + " fields, the header " +
                               std::to_string(header.fields.size()),
                           line.number);
    }
    SimLogRow row;
    for (const Column& c : kColumns) {
      const auto at = index.find(c.name);
      if (at != index.end()) row.*c.member = number(line, at->second, c.name);
    }
    if (qp != index.end())
      row.qp_iterations = static_cast<int>(number(line, qp->second, "qp_iterations"));
    if (!log.rows.empty() && !(row.time > log.rows.back().time)) {
      throw DrivenLogError("line " + std::to_string(line.number) + ", column time_s: " +
                               std::to_string(row.time) + " s is not after the row before",
                           line.number);
    }
    if (length_m && (row.s < 0.0 || row.s >= *length_m)) {
      throw DrivenLogError("line " + std::to_string(line.number) + ", column s_m: " +
                               std::to_string(row.s) + " m is outside the track's [0, " +
                               std::to_string(*length_m) + ") m (a log of another track?)",
                           line.number);
    }
    log.rows.push_back(row);
  }
  if (log.rows.size() < 2) throw DrivenLogError("the log has fewer than 2 rows");
  return log;
}

}  // namespace pitwall
