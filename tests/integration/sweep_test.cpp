// Sweep jobs end to end (docs/api.md "Sweeps"): validation before anything is queued, the fan-out
// into parts that the workers claim (two on SQLite; two worker nodes on PostgreSQL), every point
// stored and streamed, the table as JSON and CSV, cancel, and the points' lap times against
// independent cold solves (LTO jobs of the same car).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>

#include "tests/integration/postgres_nodes_fixture.hpp"
#include "tests/integration/server_fixture.hpp"

namespace pitwall::testing {
namespace {

// FSG on a small grid: a point solves in a fraction of a second.
constexpr int kNodes = 300;

json massSweep(std::int64_t track_id, double from, double to, int points, int nodes = kNodes) {
  return {{"type", "sweep"},
          {"track_id", track_id},
          {"options",
           {{"nodes", nodes},
            {"params", {{{"name", "mass_kg"}, {"from", from}, {"to", to}, {"points", points}}}}}}};
}

json withParams(std::int64_t track_id, const json& params) {
  return {{"type", "sweep"},
          {"track_id", track_id},
          {"options", {{"nodes", kNodes}, {"params", params}}}};
}

// The sweep's table and CSV once it has finished, checked against each other and against a cold
// LTO job of the default car (190 kg, point 2 of 170:230:7, a warm-started point).
void expectFinishedMassSweep(httplib::Client& c, std::int64_t track_id, std::int64_t id) {
  const json done = waitForTerminal(c, id, std::chrono::seconds(120));
  ASSERT_EQ(done["state"], "succeeded") << done.dump();
  EXPECT_EQ(done["result"]["solved"], 7);
  const auto result = c.Get("/v1/jobs/" + std::to_string(id) + "/result");
  ASSERT_TRUE(result && result->status == 200) << describe(result);
  const json table = json::parse(result->body);
  ASSERT_EQ(table["points"].size(), 7u);
  std::set<std::int64_t> parts;
  for (const json& row : table["points"]) {
    EXPECT_EQ(row["state"], "solved") << row.dump();
    parts.insert(row["part_job_id"].get<std::int64_t>());
    // Sensitivities of the swept parameter at every point, from the point's own solution.
    EXPECT_TRUE(row["s_per_unit"]["mass_kg"].is_number()) << row.dump();
  }
  EXPECT_EQ(parts.size(), 2u) << "7 points are two chains: two part jobs";
  EXPECT_TRUE(table["points"][2]["warm_start"].get<bool>());
  EXPECT_EQ(table["points"][2]["values"]["mass_kg"], 190.0);

  const json cold =
      submitJob(c, {{"type", "lto"}, {"track_id", track_id}, {"options", {{"nodes", kNodes}}}});
  const json cold_done = waitForTerminal(c, cold["id"].get<std::int64_t>());
  ASSERT_EQ(cold_done["state"], "succeeded") << cold_done.dump();
  const double cold_lap = cold_done["result"]["lap_time_s"].get<double>();
  const double warm_lap = table["points"][2]["lap_time_s"].get<double>();
  EXPECT_LT(std::abs(warm_lap - cold_lap) / cold_lap, 1e-4) << warm_lap << " vs " << cold_lap;

  const auto csv = c.Get("/v1/jobs/" + std::to_string(id) + "/result?format=csv");
  ASSERT_TRUE(csv && csv->status == 200) << describe(csv);
  EXPECT_EQ(csv->get_header_value("Content-Type").rfind("text/csv", 0), 0u);
  std::istringstream lines(csv->body);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("point,mass_kg,state,lap_time_s,s_per_unit:mass_kg,", 0), 0u) << header;
  int rows = 0;
  for (std::string line; std::getline(lines, line); ++rows) {
    // point, mass, state, lap time: the JSON's, to the CSV's 10 digits.
    std::istringstream cells(line);
    std::string point, mass, state, lap;
    std::getline(cells, point, ',');
    std::getline(cells, mass, ',');
    std::getline(cells, state, ',');
    std::getline(cells, lap, ',');
    const json& row = table["points"][static_cast<std::size_t>(rows)];
    EXPECT_EQ(std::stoi(point), rows);
    EXPECT_DOUBLE_EQ(std::stod(mass), row["values"]["mass_kg"].get<double>());
    EXPECT_EQ(state, "solved");
    EXPECT_NEAR(std::stod(lap), row["lap_time_s"].get<double>(), 1e-8);
  }
  EXPECT_EQ(rows, 7);

  const auto point = c.Get("/v1/jobs/" + std::to_string(id) + "/points/2");
  ASSERT_TRUE(point && point->status == 200) << describe(point);
  EXPECT_FALSE(json::parse(point->body)["sensitivities"]["parameters"].empty());
  const auto line = c.Get("/v1/jobs/" + std::to_string(id) + "/points/2/raceline");
  ASSERT_TRUE(line && line->status == 200) << describe(line);
  EXPECT_GT(json::parse(line->body)["points"].size(), 100u);
  EXPECT_TRUE(isProblem(c.Get("/v1/jobs/" + std::to_string(id) + "/points/7"), 404, "not_found"));
}

class SweepTest : public FsgServerTest {
 protected:
  std::vector<std::string> initialArgs() const override { return {"--workers", "2"}; }
};

TEST_F(SweepTest, MassSweepFansOutStreamsEveryPointAndMatchesAColdSolve) {
  const json job = submitJob(client(), massSweep(track_id_, 170, 230, 7));
  ASSERT_TRUE(job.is_object());
  const std::int64_t id = job["id"].get<std::int64_t>();
  EXPECT_EQ(job["type"], "sweep");
  const json parts = listItems(client(), "/v1/jobs?type=sweep_part");
  ASSERT_EQ(parts.size(), 2u);
  for (const json& p : parts) EXPECT_EQ(p["parent_job_id"], id);
  expectFinishedMassSweep(client(), track_id_, id);
  // Every point on the sweep's own stream, then its outcome.
  const SseStream events = readEvents(port(), id);
  int points = 0;
  for (const SseEvent& e : events.events) points += e.event == "point" ? 1 : 0;
  EXPECT_EQ(points, 7);
  ASSERT_FALSE(events.events.empty());
  EXPECT_EQ(events.events.back().event, "succeeded");
}

TEST_F(SweepTest, EveryBadRequestIsRefusedBeforeAnythingIsQueued) {
  const auto expectProblem = [&](const json& body, int status, const std::string& type,
                                 const std::string& text) {
    const auto r = postJob(client(), body);
    EXPECT_TRUE(isProblem(r, status, type)) << body.dump() << " -> " << describe(r);
    if (r) {
      EXPECT_NE(r->body.find(text), std::string::npos) << r->body;
    }
    return r ? json::parse(r->body, nullptr, false) : json();
  };
  const json unknown = expectProblem(
      withParams(track_id_, {{{"name", "mass"}, {"from", 150}, {"to", 250}, {"points", 3}}}), 400,
      "unknown_parameter", "did you mean 'mass_kg'");
  EXPECT_EQ(unknown["nearest_key"], "mass_kg");
  EXPECT_EQ(unknown["field"], "options.params[0].name");
  expectProblem(withParams(track_id_,
                           {{{"name", "tire_front.D"}, {"from", 1.2}, {"to", 9.0}, {"points", 3}}}),
                400, "out_of_range", "tire_front.D");
  expectProblem(
      withParams(track_id_, {{{"name", "mass_kg"}, {"from", -10}, {"to", 250}, {"points", 3}}}),
      400, "out_of_range", "must be in (0, 5000] kg");
  expectProblem(
      withParams(track_id_,
                 {{{"name", "options.vx_max_mps"}, {"from", 10}, {"to", 200}, {"points", 3}}}),
      400, "out_of_range", "must be in [1, 100] m/s");
  expectProblem(
      withParams(track_id_,
                 {{{"name", "mass_kg"}, {"from", 150}, {"to", 250}, {"points", 21}},
                  {{"name", "tire_front.D"}, {"from", 1.2}, {"to", 1.8}, {"points", 20}}}),
      400, "too_many_points", "at most 400");
  expectProblem(
      withParams(track_id_, {{{"name", "mass_kg"}, {"from", 150}, {"to", 250}, {"points", 2}},
                             {{"name", "mass_kg"}, {"from", 1}, {"to", 2}, {"points", 2}}}),
      400, "invalid_field", "swept twice");
  expectProblem(withParams(track_id_, json::array()), 400, "invalid_field",
                "one or two parameters");
  expectProblem(
      withParams(track_id_, {{{"name", "mass_kg"}, {"from", 150}, {"to", 250}, {"points", 1}}}),
      400, "invalid_field", "points >= 2");
  expectProblem(
      withParams(track_id_, {{{"name", "scheme"}, {"from", 1}, {"to", 2}, {"points", 2}}}), 400,
      "invalid_field", "cannot be swept");
  expectProblem(
      withParams(track_id_, {{{"name", "nodes"}, {"from", 100}, {"to", 200}, {"points", 2}}}), 400,
      "invalid_field", "cannot be swept");
  EXPECT_TRUE(listItems(client(), "/v1/jobs").empty());
  EXPECT_TRUE(isProblem(client().Get("/v1/jobs/1/result?format=xml"), 400, "invalid_parameter"));
}

TEST_F(SweepTest, CancellingTheSweepCancelsItsParts) {
  const json job = submitJob(client(), massSweep(track_id_, 150, 250, 13, 4000));
  const std::int64_t id = job["id"].get<std::int64_t>();
  const auto cancel = client().Post("/v1/jobs/" + std::to_string(id) + "/cancel");
  ASSERT_TRUE(cancel && (cancel->status == 200 || cancel->status == 202)) << describe(cancel);
  EXPECT_EQ(waitForTerminal(client(), id)["state"], "cancelled");
  const json parts = listItems(client(), "/v1/jobs?type=sweep_part");
  ASSERT_EQ(parts.size(), 3u);
  for (const json& p : parts) {
    EXPECT_EQ(waitForTerminal(client(), p["id"].get<std::int64_t>())["state"], "cancelled");
  }
}

class SweepQuotaTest : public FsgServerTest {
 protected:
  std::vector<std::string> initialArgs() const override { return {"--max-queued-jobs", "3"}; }
};

TEST_F(SweepQuotaTest, ASweepCountsItselfAndItsPartsInTheQueueShare) {
  // 13 points: the sweep and 3 parts, 4 queued jobs for a quota of 3.
  const auto r = postJob(client(), massSweep(track_id_, 150, 250, 13, 4000));
  ASSERT_TRUE(isProblem(r, 429, "quota_exceeded")) << describe(r);
  EXPECT_NE(r->body.find("this sweep would queue 4: itself and 3 parts"), std::string::npos)
      << r->body;
  EXPECT_TRUE(listItems(client(), "/v1/jobs").empty());
}

class PostgresSweepTest : public PostgresNodesTest {};

TEST_F(PostgresSweepTest, TwoWorkerNodesShareTheSweepsParts) {
  ServerProcess& api = startNode("api", "api-1", {});
  startNode("worker", "worker-a", {});
  startNode("worker", "worker-b", {});
  auto c = makeClient(api.port());
  const json track = uploadFsg(*c);
  ASSERT_TRUE(track.is_object());
  const std::int64_t track_id = track["id"].get<std::int64_t>();
  const json job = submitJob(*c, massSweep(track_id, 170, 230, 7));
  const std::int64_t id = job["id"].get<std::int64_t>();
  expectFinishedMassSweep(*c, track_id, id);
  // The sweep on one node; its parts on both (the sweep's own worker takes one when it can).
  std::set<std::string> nodes;
  nodes.insert(getJob(*c, id)["worker_node"].get<std::string>());
  for (const json& p : listItems(*c, "/v1/jobs?type=sweep_part")) {
    nodes.insert(p["worker_node"].get<std::string>());
  }
  EXPECT_EQ(nodes.size(), 2u);
}

}  // namespace
}  // namespace pitwall::testing
