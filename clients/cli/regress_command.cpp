// pitwall regress: the nightly lap-time regression (docs/regress.md).
#include <chrono>
#include <ctime>
#include <iostream>
#include <random>

#include "clients/cli/command_line.hpp"
#include "clients/cli/commands.hpp"
#include "clients/cli/server_client.hpp"
#include "clients/regress/regress_compare.hpp"
#include "clients/regress/regress_report.hpp"
#include "clients/regress/regress_runner.hpp"
#include "pitwall_version.hpp"

namespace pitwall::cli {

namespace {

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buffer;
}

std::vector<regress::RunRecord> historyFromServer(ServerClient& client, const std::string& suite) {
  std::vector<regress::RunRecord> out;
  const nlohmann::json page = client.getJson("/v1/regress-runs?limit=50&suite=" + suite);
  for (const nlohmann::json& run : page.at("items")) {
    regress::RunRecord r;
    r.label = "run #" + std::to_string(run.at("id").get<std::int64_t>());
    r.created_at = run.at("created_at").get<std::string>();
    r.solver_version = run.at("solver_version").get<std::string>();
    for (const nlohmann::json& c : run.at("results")) {
      regress::CaseResult cr = regress::caseResultFromJson(c);
      r.results[cr.name] = cr;
    }
    out.push_back(std::move(r));
    out.back().passed = run.at("passed").get<bool>();
    if (!out.back().passed) out.back().label += " (regressed)";
  }
  return out;
}

}  // namespace

int runRegressCommand(const std::vector<std::string>& args) {
  const CommandLine cl(args,
                       {"suite", "server", "token", "baseline", "junit", "html", "data-dir",
                        "write-baseline", "run-key"},
                       {"local", "against-db", "no-record"});
  if (!cl.positional().empty())
    throw UsageError("unexpected argument '" + cl.positional()[0] + "'");
  const std::string suite_path = cl.required("suite");
  const bool local = cl.flag("local");
  if (local == (cl.option("server").has_value())) {
    if (local || !std::getenv("PITWALL_SERVER")) {
      throw UsageError("regress needs exactly one of --local or --server URL");
    }
  }
  if (cl.flag("against-db") && local)
    throw UsageError("--against-db needs a server (the history is in its database)");
  if (cl.flag("against-db") == cl.option("baseline").has_value() && !cl.option("write-baseline")) {
    throw UsageError("regress needs exactly one of --baseline FILE or --against-db");
  }
  const std::string junit = cl.option("junit").value_or("regress-junit.xml");
  const std::string html = cl.option("html").value_or("regress-report.html");

  regress::Suite suite;
  regress::RunRecord baseline;
  try {
    suite = regress::loadSuite(suite_path, cl.option("data-dir"));
    if (auto b = cl.option("baseline")) baseline = regress::loadBaseline(*b);
  } catch (const std::exception& e) {
    std::cerr << "pitwall: " << e.what() << "\n";
    std::cout << nlohmann::json{{"status", "bad_input"}, {"error", e.what()}}.dump() << std::endl;
    return static_cast<int>(kExitBadInput);
  }
  const auto log = [](const std::string& line) { std::cerr << "regress: " << line << "\n"; };

  try {
    std::vector<regress::CaseResult> results;
    std::vector<regress::RunRecord> history;
    std::unique_ptr<ServerClient> client;
    const auto started = std::chrono::steady_clock::now();
    if (local) {
      results = regress::runLocal(suite, log);
    } else {
      client = std::make_unique<ServerClient>(serverUrl(cl.option("server")),
                                              serverToken(cl.option("token")));
      history = historyFromServer(*client, suite.name);
      std::random_device rd;
      const std::string key = cl.option("run-key").value_or(utcNow() + "-" + std::to_string(rd()));
      results = regress::runOnServer(*client, suite, key, log);
    }
    regress::RunRecord current;
    current.label = "this run";
    current.created_at = utcNow();
    current.solver_version = PITWALL_VERSION;
    for (const regress::CaseResult& r : results) current.results[r.name] = r;

    if (auto out = cl.option("write-baseline")) {
      regress::writeBaseline(*out, suite, current);
      log("baseline written to " + *out);
    }
    if (cl.flag("against-db")) {
      // The newest run that passed: a regression stays visible until it is fixed, instead of
      // becoming tomorrow's baseline.
      const auto good = std::find_if(history.begin(), history.end(),
                                     [](const regress::RunRecord& r) { return r.passed; });
      if (good == history.end()) {
        log("no passing run of suite '" + suite.name +
            "' in the database: this run becomes the first");
        baseline = current;
        baseline.label = "this run (no history yet)";
      } else {
        baseline = *good;
      }
    } else if (!cl.option("baseline")) {
      baseline = current;  // only --write-baseline: nothing to compare with
      baseline.label = "itself (baseline written)";
    }
    const std::vector<regress::Verdict> verdicts =
        regress::compare(suite, results, baseline, history);
    int failures = 0;
    for (const regress::Verdict& v : verdicts) {
      if (v.passed) continue;
      ++failures;
      for (const std::string& f : v.failures) {
        std::cerr << "REGRESSION " << v.name << ": " << f << " (since " << v.since << ")\n";
      }
    }
    regress::writeJUnit(junit, suite, verdicts, results);
    regress::writeHtmlReport(html, suite, verdicts, results, baseline, history,
                             client ? std::optional(client->baseUrl()) : std::nullopt);
    if (client && !cl.flag("no-record")) {
      nlohmann::json items = nlohmann::json::array();
      for (const regress::CaseResult& r : results) items.push_back(regress::toJson(r));
      client->postJson("/v1/regress-runs", {{"suite", suite.name},
                                            {"solver_version", PITWALL_VERSION},
                                            {"passed", failures == 0},
                                            {"results", items}});
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    nlohmann::json summary = {{"status", failures == 0 ? "passed" : "regressed"},
                              {"suite", suite.name},
                              {"cases", verdicts.size()},
                              {"regressed", failures},
                              {"baseline", baseline.label},
                              {"junit", junit},
                              {"html", html},
                              {"wall_time_s", wall}};
    nlohmann::json regressed = nlohmann::json::array();
    for (const regress::Verdict& v : verdicts) {
      if (!v.passed)
        regressed.push_back({{"case", v.name}, {"failures", v.failures}, {"since", v.since}});
    }
    summary["regressions"] = regressed;
    std::cout << summary.dump() << std::endl;
    return failures == 0 ? static_cast<int>(kExitOk) : static_cast<int>(kExitNotSolved);
  } catch (const RemoteError& e) {
    std::cerr << "pitwall: " << e.what() << "\n";
    std::cout << nlohmann::json{{"status", "error"}, {"error", e.what()}}.dump() << std::endl;
    return e.exitCode();
  }
}

}  // namespace pitwall::cli
