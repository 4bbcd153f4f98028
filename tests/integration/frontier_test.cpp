// Frontier jobs end to end (docs/api.md "Frontiers"): the lap-time-versus-energy frontier of FSG
// judged against what its own rows did not produce: monotone (a larger budget never makes the lap
// slower); its slope, the central difference of neighbouring points (each its own NLP solve),
// equal to the seconds per kWh each point reports from its budget's multiplier within 2%; a
// budget above what the free lap takes gives the free lap of an LTO job without a budget. And
// every bad range refused with a 400 before anything is queued.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "tests/integration/server_fixture.hpp"

namespace pitwall::testing {
namespace {

// FSG on a small grid (its free lap takes 0.0698 kWh on the default grid with the default model,
// car; 0.0747 with paper): a point solves in about a second.
constexpr int kNodes = 300;

json frontier(std::int64_t track_id, double from, double to, int points) {
  return {{"type", "frontier"},
          {"track_id", track_id},
          {"options",
           {{"nodes", kNodes}, {"energy", {{"from", from}, {"to", to}, {"points", points}}}}}};
}

class FrontierTest : public FsgServerTest {
 protected:
  std::vector<std::string> initialArgs() const override { return {"--workers", "2"}; }

  json finishedTable(const json& body) {
    const json job = submitJob(client(), body);
    if (!job.is_object()) return json();
    const std::int64_t id = job["id"].get<std::int64_t>();
    EXPECT_EQ(job["type"], "frontier");
    const json done = waitForTerminal(client(), id, std::chrono::seconds(120));
    EXPECT_EQ(done["state"], "succeeded") << done.dump();
    const auto result = client().Get("/v1/jobs/" + std::to_string(id) + "/result");
    EXPECT_TRUE(result && result->status == 200) << describe(result);
    return result ? json::parse(result->body) : json();
  }
};

TEST_F(FrontierTest, MonotoneItsSlopeIsTheSecondsPerKwhAndItEndsAtTheFreeLap) {
  const json free_lap = runLto(track_id_, kNodes);
  ASSERT_EQ(free_lap["state"], "succeeded") << free_lap.dump();
  const double free_time = free_lap["result"]["lap_time_s"].get<double>();
  const double free_energy = free_lap["result"]["energy_per_lap_kwh"].get<double>();
  ASSERT_GT(free_energy, 0.06);
  ASSERT_LT(free_energy, 0.08);

  // From 60% of the free lap's energy to a budget above it.
  const double top = 1.1 * free_energy;
  const json wide = finishedTable(frontier(track_id_, 0.6 * free_energy, top, 4));
  ASSERT_EQ(wide["points"].size(), 4u) << wide.dump();
  EXPECT_EQ(wide["type"], "frontier");
  EXPECT_TRUE(wide["energy_budget"].get<bool>());
  double last = INFINITY;
  for (const json& row : wide["points"]) {
    ASSERT_EQ(row["state"], "solved") << row.dump();
    const double budget = row["values"]["energy_per_lap_kwh"].get<double>();
    const double lap = row["lap_time_s"].get<double>();
    EXPECT_LE(row["energy_per_lap_kwh"].get<double>(), budget * (1.0 + 1e-6)) << row.dump();
    EXPECT_LE(lap, last + 1e-6) << "a larger budget, a slower lap: " << row.dump();
    last = lap;
    // The swept parameter's own sensitivity is the budget's seconds per kWh.
    EXPECT_EQ(row["s_per_unit"]["energy_per_lap_kwh"], row["seconds_per_kwh"]);
  }
  // The tightest budget binds: a second and more on a 19 s lap.
  EXPECT_GT(wide["points"][0]["lap_time_s"].get<double>(), free_time + 0.5);
  EXPECT_LT(wide["points"][0]["seconds_per_kwh"].get<double>(), -10.0);
  // Above the free lap's energy the budget does not bind: the LTO job's lap without one.
  const json& loose = wide["points"][3];
  EXPECT_LT(std::abs(loose["lap_time_s"].get<double>() - free_time) / free_time, 1e-4)
      << loose.dump() << " vs " << free_time;
  EXPECT_NEAR(loose["energy_per_lap_kwh"].get<double>(), free_energy, 1e-3 * free_energy);
  EXPECT_LT(std::abs(loose["seconds_per_kwh"].get<double>()), 1.0) << loose.dump();

  // Central differences at 80% of the free lap's energy with neighbours 1% of it away
  // (h = 0.0007 kWh on the car model): the curvature of the frontier there moves a difference of
  // that spacing by well under 1% (the 0.6 -> 0.8 -> 1.0 points above change the slope by a factor
  // of ~3).
  const double centre = 0.8 * free_energy;
  const double h = 0.01 * free_energy;
  const json fine = finishedTable(frontier(track_id_, centre - h, centre + h, 3));
  ASSERT_EQ(fine["points"].size(), 3u) << fine.dump();
  for (const json& row : fine["points"]) ASSERT_EQ(row["state"], "solved") << row.dump();
  const double slope = (fine["points"][2]["lap_time_s"].get<double>() -
                        fine["points"][0]["lap_time_s"].get<double>()) /
                       (2.0 * h);
  const double reported = fine["points"][1]["seconds_per_kwh"].get<double>();
  EXPECT_LT(slope, 0.0);
  EXPECT_NEAR(reported, slope, 0.02 * std::abs(slope)) << fine.dump();
  RecordProperty("seconds_per_kwh", std::to_string(reported));
  RecordProperty("central_difference", std::to_string(slope));

  // The CSV's rows are the JSON's, with the energy used and the seconds per kWh.
  const std::int64_t id = fine["job_id"].get<std::int64_t>();
  const auto csv = client().Get("/v1/jobs/" + std::to_string(id) + "/result?format=csv");
  ASSERT_TRUE(csv && csv->status == 200) << describe(csv);
  EXPECT_NE(csv->get_header_value("Content-Disposition").find("frontier.csv"), std::string::npos);
  std::istringstream lines(csv->body);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("point,energy_per_lap_kwh,state,lap_time_s,s_per_unit:energy_per_lap_kwh,"
                         "used:energy_per_lap_kwh,seconds_per_kwh,",
                         0),
            0u)
      << header;
  int rows = 0;
  for (std::string line; std::getline(lines, line); ++rows) {
    std::vector<std::string> cells;
    std::istringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    ASSERT_GE(cells.size(), 7u) << line;
    const json& row = fine["points"][static_cast<std::size_t>(rows)];
    EXPECT_NEAR(std::stod(cells[3]), row["lap_time_s"].get<double>(), 1e-8);
    EXPECT_NEAR(std::stod(cells[5]), row["energy_per_lap_kwh"].get<double>(), 1e-10);
    EXPECT_NEAR(std::stod(cells[6]), row["seconds_per_kwh"].get<double>(),
                1e-8 * std::abs(row["seconds_per_kwh"].get<double>()));
  }
  EXPECT_EQ(rows, 3);
  const json listed = listItems(client(), "/v1/jobs?type=frontier");
  EXPECT_EQ(listed.size(), 2u);
}

TEST_F(FrontierTest, EveryBadRangeIsRefusedBeforeAnythingIsQueued) {
  const auto expectProblem = [&](const json& body, const std::string& type,
                                 const std::string& text) {
    const auto r = postJob(client(), body);
    EXPECT_TRUE(isProblem(r, 400, type)) << body.dump() << " -> " << describe(r);
    if (r) {
      EXPECT_NE(r->body.find(text), std::string::npos) << r->body;
    }
    return r ? json::parse(r->body, nullptr, false) : json();
  };
  // Below what rolling resistance and drag alone take over the shortest path (0.0163 kWh on
  // FSG: 181 N at 1 m/s over its 276 m at 85%).
  const json least =
      expectProblem(frontier(track_id_, 0.01, 0.05, 3), "budget_below_least", "is below the");
  EXPECT_EQ(least["field"], "options.energy.from");
  EXPECT_GT(least["least_kwh"].get<double>(), 0.01);
  EXPECT_LT(least["least_kwh"].get<double>(), 0.03);
  // Below the budget option's own range.
  expectProblem(frontier(track_id_, 0.0001, 0.05, 3), "invalid_field", "options.energy.from");
  expectProblem(frontier(track_id_, 0.06, 0.05, 3), "invalid_field", "the budgets must rise");
  expectProblem(frontier(track_id_, 0.06, 0.06, 3), "invalid_field", "the budgets must rise");
  expectProblem(frontier(track_id_, 0.04, 0.07, 52), "invalid_field", "options.energy.points");
  expectProblem(frontier(track_id_, 0.04, 0.07, 1), "invalid_field", "options.energy.points");
  expectProblem(frontier(track_id_, -0.01, 0.07, 3), "invalid_field", "options.energy.from");
  json text = frontier(track_id_, 0.04, 0.07, 3);
  text["options"]["energy"]["to"] = "NaN";
  expectProblem(text, "invalid_field", "options.energy.to");
  json own_budget = frontier(track_id_, 0.04, 0.07, 3);
  own_budget["options"]["energy_per_lap_kwh"] = 0.05;
  expectProblem(own_budget, "invalid_field", "sweeps the energy budget itself");
  json missing = frontier(track_id_, 0.04, 0.07, 3);
  missing["options"].erase("energy");
  expectProblem(missing, "invalid_field", "options.energy");
  json typo = frontier(track_id_, 0.04, 0.07, 3);
  typo["options"]["energy"]["point"] = 3;
  expectProblem(typo, "invalid_field", "options.energy.point");
  EXPECT_TRUE(listItems(client(), "/v1/jobs").empty());
}

}  // namespace
}  // namespace pitwall::testing
