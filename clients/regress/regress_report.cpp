#include "clients/regress/regress_report.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pitwall::regress {

namespace {

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string number(double v, int digits = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

const CaseResult* findResult(const std::vector<CaseResult>& results, const std::string& name) {
  for (const CaseResult& r : results) {
    if (r.name == name) return &r;
  }
  return nullptr;
}

using LapPoints = std::vector<std::pair<std::string, std::optional<double>>>;

// Lap time over runs as an inline SVG: grey band = baseline + tolerance, red dots = regressed.
std::string lapTimePlot(const LapPoints& points, std::optional<double> base,
                        const Tolerances& tol) {
  const double allowed = base ? lapTimeAllowance(*base, tol) : 0.0;
  const double w = 360, h = 110, pad = 34;
  double lo = 1e300, hi = -1e300;
  for (const auto& [label, v] : points) {
    if (v) lo = std::min(lo, *v), hi = std::max(hi, *v);
  }
  if (base) lo = std::min(lo, *base), hi = std::max(hi, *base + allowed);
  if (lo > hi) return "<svg width='360' height='110'><text x='10' y='55'>no lap times</text></svg>";
  if (hi - lo < 1e-3) lo -= 0.01, hi += 0.01;
  const double margin = 0.1 * (hi - lo);
  lo -= margin, hi += margin;
  auto x = [&](std::size_t i) {
    return points.size() < 2 ? w / 2
                             : pad + (w - pad - 8) * static_cast<double>(i) /
                                         static_cast<double>(points.size() - 1);
  };
  auto y = [&](double v) { return 8 + (h - 24) * (hi - v) / (hi - lo); };
  std::ostringstream svg;
  svg << "<svg width='" << w << "' height='" << h << "' class='plot'>";
  if (base) {
    svg << "<rect x='" << pad << "' y='" << y(*base + allowed) << "' width='" << w - pad - 8
        << "' height='" << std::max(1.0, y(*base) - y(*base + allowed))
        << "' fill='#ddd'/><line x1='" << pad << "' x2='" << w - 8 << "' y1='" << y(*base)
        << "' y2='" << y(*base) << "' stroke='#888' stroke-dasharray='4 3'/>";
  }
  svg << "<text x='2' y='" << y(hi - margin) + 4 << "' font-size='10'>" << number(hi - margin)
      << "</text><text x='2' y='" << y(lo + margin) + 4 << "' font-size='10'>"
      << number(lo + margin) << "</text>";
  std::string path;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].second) continue;
    path += (path.empty() ? "M" : "L") + number(x(i), 1) + "," + number(y(*points[i].second), 1);
  }
  svg << "<path d='" << path << "' fill='none' stroke='#2060c0'/>";
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& [label, v] = points[i];
    if (!v) {
      svg << "<text x='" << x(i) - 3 << "' y='" << h - 14
          << "' fill='#c00' font-size='11'>×</text>";
      continue;
    }
    const bool bad = base && *v - *base > allowed;
    svg << "<circle cx='" << x(i) << "' cy='" << y(*v) << "' r='3.5' fill='"
        << (bad ? "#c00" : "#2060c0") << "'><title>" << escape(label) << ": " << number(*v)
        << " s</title></circle>";
  }
  svg << "<text x='" << pad << "' y='" << h - 2 << "' font-size='10'>"
      << escape(points.front().first) << "</text><text x='" << w - 8 << "' y='" << h - 2
      << "' font-size='10' text-anchor='end'>" << escape(points.back().first) << "</text></svg>";
  return svg.str();
}

// One case's lap (LTO or closed loop, by `lap`) in each past run, oldest first, then this run.
LapPoints lapsOverRuns(const std::string& name, std::optional<double> CaseResult::*lap,
                       const std::vector<RunRecord>& history, const CaseResult* current) {
  LapPoints points;
  for (auto it = history.rbegin(); it != history.rend(); ++it) {
    const auto past = it->results.find(name);
    if (past != it->results.end()) points.emplace_back(it->label, past->second.*lap);
  }
  points.emplace_back("this run", current ? current->*lap : std::nullopt);
  return points;
}

// Three cells of the verdict table: this run's lap, the baseline's, and the difference.
// `kind` ("lto" or "sim") names the cells' class, so the columns can be told apart.
std::string lapCells(const std::string& kind, std::optional<double> lap,
                     std::optional<double> base) {
  const std::string open = "<td class='" + kind;
  std::string cells = open + "-lap'>" + (lap ? number(*lap) : "–") + "</td>" + open +
                      "-baseline'>" + (base ? number(*base) : "–") + "</td>" + open + "-delta'>";
  if (lap && base) {
    cells += number(*lap - *base) + " s (" + number(100.0 * (*lap - *base) / *base, 2) + "%)";
  } else {
    cells += "–";
  }
  return cells + "</td>";
}

}  // namespace

void writeJUnit(const std::string& path, const Suite& suite, const std::vector<Verdict>& verdicts,
                const std::vector<CaseResult>& current) {
  int failures = 0;
  for (const Verdict& v : verdicts) failures += v.passed ? 0 : 1;
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n<testsuite name=\""
      << escape(suite.name) << "\" tests=\"" << verdicts.size() << "\" failures=\"" << failures
      << "\">\n";
  for (const Verdict& v : verdicts) {
    const CaseResult* r = findResult(current, v.name);
    xml << "  <testcase classname=\"" << escape(suite.name) << "\" name=\"" << escape(v.name)
        << "\" time=\"" << (r && r->solve_time_s ? number(*r->solve_time_s) : "0") << "\">";
    if (!v.passed) {
      std::string message;
      for (const std::string& f : v.failures) message += (message.empty() ? "" : "; ") + f;
      xml << "\n    <failure message=\"" << escape(message) << "\">" << escape(message)
          << "\nsince: " << escape(v.since) << "</failure>\n  ";
    }
    if (!v.notes.empty()) {
      xml << "<system-out>";
      for (const std::string& n : v.notes) xml << escape(n) << "\n";
      xml << "</system-out>";
    }
    xml << "</testcase>\n";
  }
  xml << "</testsuite>\n</testsuites>\n";
  writeFile(path, xml.str());
}

std::string compareLink(const std::string& server_url, std::int64_t baseline_job,
                        std::int64_t new_job) {
  std::string base = server_url;
  while (!base.empty() && base.back() == '/') base.pop_back();
  return base + "/#compare=" + std::to_string(baseline_job) + "," + std::to_string(new_job);
}

void writeHtmlReport(const std::string& path, const Suite& suite,
                     const std::vector<Verdict>& verdicts, const std::vector<CaseResult>& current,
                     const RunRecord& baseline, const std::vector<RunRecord>& history,
                     const std::optional<std::string>& server_url) {
  int failures = 0;
  for (const Verdict& v : verdicts) failures += v.passed ? 0 : 1;
  std::ostringstream html;
  html
      << "<!doctype html><html><head><meta charset='utf-8'><title>pitwall regress: "
      << escape(suite.name) << "</title><style>body{font:14px system-ui,sans-serif;margin:24px}"
      << "table{border-collapse:collapse}td,th{border-bottom:1px solid #ddd;padding:4px 8px;"
      << "text-align:left;vertical-align:top}.fail{color:#b00;font-weight:600}.pass{color:#070}"
      << ".plots{display:flex;flex-wrap:wrap;gap:16px}.plots div{border:1px solid #eee;padding:6px}"
      << "</style></head><body><h1>pitwall regress: " << escape(suite.name) << "</h1><p class='"
      << (failures ? "fail'>" + std::to_string(failures) + " of " +
                         std::to_string(verdicts.size()) + " cases regressed"
                   : std::string("pass'>all ") + std::to_string(verdicts.size()) +
                         " cases within tolerance")
      << "</p><p>Compared with " << escape(baseline.label) << " (" << escape(baseline.created_at)
      << ", solver " << escape(baseline.solver_version) << ").</p>";
  html << "<table><tr><th>case</th><th>verdict</th><th>LTO lap s</th><th>baseline s</th>"
       << "<th>Δ</th><th>closed-loop lap s</th><th>baseline s</th><th>Δ</th><th>solve s</th>"
       << "<th>what</th><th>since</th></tr>";
  for (const Verdict& v : verdicts) {
    const CaseResult* r = findResult(current, v.name);
    const auto base = baseline.results.find(v.name);
    const CaseResult* b = base != baseline.results.end() ? &base->second : nullptr;
    html << "<tr><td>" << escape(v.name) << "</td><td class='"
         << (v.passed ? "pass'>ok" : "fail'>REGRESSED") << "</td>"
         << lapCells("lto", r ? r->lap_time_s : std::nullopt, b ? b->lap_time_s : std::nullopt)
         << lapCells("sim", r ? r->sim_lap_time_s : std::nullopt,
                     b ? b->sim_lap_time_s : std::nullopt)
         << "<td>" << (r && r->solve_time_s ? number(*r->solve_time_s, 2) : "–") << "</td><td>";
    for (const std::string& f : v.failures) html << escape(f) << "<br>";
    if (!v.passed && server_url && r && r->job_id && b && b->job_id && *b->job_id != *r->job_id) {
      html << "<a class='compare' href='"
           << escape(compareLink(*server_url, *b->job_id, *r->job_id))
           << "'>compare race lines: baseline job " << *b->job_id << " vs job " << *r->job_id
           << "</a><br>";
    }
    for (const std::string& n : v.notes) html << "<i>" << escape(n) << "</i><br>";
    html << "</td><td>" << escape(v.since) << "</td></tr>";
  }
  html << "</table><h2>Lap time over runs</h2><p>The LTO's lap, and for a case with a sim the "
       << "closed-loop MPC-Curv lap beside it. Grey band: baseline + tolerance. Red: regressed. "
       << "× : not solved (LTO) or not completed (closed loop).</p><div class='plots'>";
  for (const RegressCase& c : suite.cases) {
    const auto base = baseline.results.find(c.name);
    const CaseResult* b = base != baseline.results.end() ? &base->second : nullptr;
    const CaseResult* r = findResult(current, c.name);
    html << "<div><b>" << escape(c.name) << "</b><br>"
         << lapTimePlot(lapsOverRuns(c.name, &CaseResult::lap_time_s, history, r),
                        b ? b->lap_time_s : std::nullopt, c.tolerances);
    if (c.sim_options) {
      html << "<br>closed loop<br>"
           << lapTimePlot(lapsOverRuns(c.name, &CaseResult::sim_lap_time_s, history, r),
                          b ? b->sim_lap_time_s : std::nullopt, c.tolerances);
    }
    html << "</div>";
  }
  html << "</div></body></html>\n";
  writeFile(path, html.str());
}

}  // namespace pitwall::regress
