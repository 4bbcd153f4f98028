// The nightly report's verdict table: the LTO's lap and the closed-loop lap in columns of their
// own, each beside its baseline and the difference; a plot of the closed-loop lap over runs for
// a case with a sim.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "clients/regress/regress_compare.hpp"
#include "clients/regress/regress_report.hpp"
#include "tests/service/temp_dir.hpp"

namespace pitwall::regress {
namespace {

CaseResult solved(const std::string& name, double lap, std::optional<double> sim_lap) {
  CaseResult r;
  r.name = name;
  r.status = "solved";
  r.model = "paper";
  r.lap_time_s = lap;
  r.solve_time_s = 0.9;
  r.sim_lap_time_s = sim_lap;
  return r;
}

RegressCase lapCase(const std::string& name, bool with_sim) {
  RegressCase c;
  c.name = name;
  c.track_path = "FSG.yaml";
  if (with_sim) c.sim_options = nlohmann::json{{"laps", 1}};
  return c;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The table row of one case, from its name cell to the row's end.
std::string rowOf(const std::string& html, const std::string& name) {
  const std::size_t start = html.find("<tr><td>" + name + "</td>");
  if (start == std::string::npos) return "";
  return html.substr(start, html.find("</tr>", start) - start);
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

struct Report {
  std::string html;
  std::vector<Verdict> verdicts;
};

Report writeReport(const std::vector<CaseResult>& current) {
  Suite suite;
  suite.name = "ci-smoke";
  suite.cases = {lapCase("FSG/gotthard", false), lapCase("FSG-closed-loop/gotthard", true),
                 lapCase("small/gotthard", true)};
  RunRecord baseline;
  baseline.label = "baseline ci_smoke_baseline.json";
  for (const CaseResult& r : {solved("FSG/gotthard", 19.454, std::nullopt),
                              solved("FSG-closed-loop/gotthard", 19.454, 19.990),
                              solved("small/gotthard", 9.464, 10.125)}) {
    baseline.results[r.name] = r;
  }
  Report report;
  report.verdicts = compare(suite, current, baseline, {});
  testing::TempDir dir;
  writeHtmlReport(dir.file("report.html"), suite, report.verdicts, current, baseline, {});
  report.html = readFile(dir.file("report.html"));
  return report;
}

TEST(RegressReport, ClosedLoopLapHasColumnsOfItsOwn) {
  const Report report = writeReport({solved("FSG/gotthard", 19.455, std::nullopt),
                                     solved("FSG-closed-loop/gotthard", 19.456, 20.004),
                                     solved("small/gotthard", 9.465, 10.126)});
  ASSERT_EQ(count(report.html, "<th>closed-loop lap s</th>"), 1u);
  const std::string loop = rowOf(report.html, "FSG-closed-loop/gotthard");
  ASSERT_FALSE(loop.empty()) << report.html;
  // The LTO's lap stays in its column; the closed-loop lap is in its own, against its baseline.
  EXPECT_NE(loop.find("<td class='lto-lap'>19.456</td><td class='lto-baseline'>19.454</td>"
                      "<td class='lto-delta'>0.002 s (0.01%)</td>"),
            std::string::npos)
      << loop;
  EXPECT_NE(loop.find("<td class='sim-lap'>20.004</td><td class='sim-baseline'>19.990</td>"
                      "<td class='sim-delta'>0.014 s (0.07%)</td>"),
            std::string::npos)
      << loop;
  // A case without a sim has no closed-loop lap.
  const std::string lto_only = rowOf(report.html, "FSG/gotthard");
  EXPECT_NE(lto_only.find("<td class='sim-lap'>–</td><td class='sim-baseline'>–</td>"
                          "<td class='sim-delta'>–</td>"),
            std::string::npos)
      << lto_only;
  // One plot per case, and a closed-loop plot for each of the two cases with a sim.
  EXPECT_EQ(count(report.html, "<svg"), 5u);
  EXPECT_EQ(count(report.html, "<br>closed loop<br>"), 2u);
  EXPECT_EQ(count(report.html, "20.004 s</title>"), 1u) << "the closed-loop plot's point";
}

TEST(RegressReport, ClosedLoopLapThatDidNotFinishIsMarked) {
  CaseResult crashed = solved("FSG-closed-loop/gotthard", 19.454, std::nullopt);
  crashed.error = "sim left the track";
  const Report report = writeReport({solved("FSG/gotthard", 19.454, std::nullopt), crashed,
                                     solved("small/gotthard", 9.464, 10.3)});
  const std::string loop = rowOf(report.html, "FSG-closed-loop/gotthard");
  EXPECT_NE(loop.find("REGRESSED"), std::string::npos) << loop;
  EXPECT_NE(loop.find("<td class='sim-lap'>–</td><td class='sim-baseline'>19.990</td>"),
            std::string::npos)
      << loop;
  EXPECT_NE(loop.find("closed-loop lap not completed (baseline 19.990 s)"), std::string::npos)
      << loop;
  // Slower than its baseline by more than the tolerance: regressed, by how much in its cells.
  const std::string slow = rowOf(report.html, "small/gotthard");
  EXPECT_NE(slow.find("REGRESSED"), std::string::npos) << slow;
  EXPECT_NE(slow.find("<td class='sim-delta'>0.175 s (1.73%)</td>"), std::string::npos) << slow;
}

}  // namespace
}  // namespace pitwall::regress
