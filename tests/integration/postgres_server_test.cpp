// pitwall-server on PostgreSQL (--db postgresql://…): jobs end to end, and the database server
// going away under a running service.
#include <gtest/gtest.h>

#include <memory>

#include "tests/integration/server_fixture.hpp"
#include "tests/service/postgres_test_server.hpp"

namespace pitwall::testing {
namespace {

class PostgresServerTest : public ServerTest {
 protected:
  void SetUp() override {
    if (PostgresTestServer::optedOut()) GTEST_SKIP() << "PITWALL_SKIP_POSTGRES_TESTS=1";
    postgres_ = std::make_unique<PostgresTestServer>();
    start({"--db", postgres_->url(), "--workers", "1"});
    const json track = uploadFsg(client());
    ASSERT_TRUE(track.is_object());
    track_id_ = track["id"].get<std::int64_t>();
  }
  std::unique_ptr<PostgresTestServer> postgres_;
  std::int64_t track_id_ = 0;
};

TEST_F(PostgresServerTest, LtoAndSimJobsRunAndTheirResultsComeFromTheDatabase) {
  const json lto = submitJob(
      client(), {{"type", "lto"}, {"track_id", track_id_}, {"options", {{"nodes", 300}}}});
  const std::int64_t id = lto["id"].get<std::int64_t>();
  const json done = waitForTerminal(client(), id);
  ASSERT_EQ(done["state"], "succeeded") << done.dump();
  EXPECT_EQ(done["attempts"], 1);
  const SseStream all = readEvents(port(), id);
  ASSERT_GE(all.events.size(), 4u);
  EXPECT_EQ(all.events.front().event, "queued");
  EXPECT_EQ(all.events.back().event, "succeeded");
  const SseStream rest = readEvents(port(), id, all.events.size() - 2);
  ASSERT_EQ(rest.events.size(), 2u);  // Last-Event-ID resumes after the given event
  EXPECT_EQ(*rest.events.front().id, static_cast<std::int64_t>(all.events.size() - 1));
  const auto line = client().Get("/v1/jobs/" + std::to_string(id) + "/raceline");
  ASSERT_TRUE(line && line->status == 200) << describe(line);
  EXPECT_NE(line->body.find("lap time"), std::string::npos);

  const json sim = submitJob(client(), {{"type", "sim"},
                                        {"track_id", track_id_},
                                        {"lto_job_id", id},
                                        {"options", {{"laps", 1}}}});
  const json sim_done = waitForTerminal(client(), sim["id"].get<std::int64_t>());
  ASSERT_EQ(sim_done["state"], "succeeded") << sim_done.dump();
  const auto log = client().Get("/v1/jobs/" + std::to_string(sim["id"].get<int>()) + "/log");
  ASSERT_TRUE(log && log->status == 200) << describe(log);
  EXPECT_GT(log->body.size(), 100u);

  // The lap identified: the car stored in the job's transaction, with its links.
  const auto uploaded = client().Post("/v1/logs?name=lap", log->body, "text/csv");
  ASSERT_TRUE(uploaded && uploaded->status == 201) << describe(uploaded);
  const json log_record = json::parse(uploaded->body);
  const json identify = submitJob(
      client(), {{"type", "identify"}, {"track_id", track_id_}, {"log_id", log_record["id"]}});
  const json identified = waitForTerminal(client(), identify["id"].get<std::int64_t>());
  ASSERT_EQ(identified["state"], "succeeded") << identified.dump();
  ASSERT_TRUE(identified["identified_vehicle_id"].is_number()) << identified.dump();
  const auto vehicle = client().Get(
      "/v1/vehicles/" + std::to_string(identified["identified_vehicle_id"].get<std::int64_t>()));
  ASSERT_TRUE(vehicle && vehicle->status == 200) << describe(vehicle);
  const json links = json::parse(vehicle->body)["identified"];
  EXPECT_EQ(links["job_id"], identified["id"]);
  EXPECT_EQ(links["log_id"], log_record["id"]);
  EXPECT_EQ(links["parent_vehicle_id"], identified["vehicle_id"]);
}

TEST_F(PostgresServerTest, UnreachableDatabaseIs503AndTheServiceComesBackWithIt) {
  postgres_->stop();
  const auto health = client().Get("/healthz");
  ASSERT_TRUE(health) << describe(health);
  EXPECT_EQ(health->status, 503) << health->body;
  EXPECT_EQ(bodyJson(health)["type"], "/problems/database_unavailable") << health->body;
  EXPECT_EQ(health->get_header_value("Retry-After"), "5");
  const auto tracks = client().Get("/v1/tracks");
  ASSERT_TRUE(tracks);
  EXPECT_EQ(tracks->status, 503);

  postgres_->start();
  const auto back = client().Get("/healthz");
  ASSERT_TRUE(back && back->status == 200) << describe(back);
  // The upload from before the outage is still there, and new jobs run.
  EXPECT_EQ(listItems(client(), "/v1/tracks").size(), 1u);
  const json job = submitJob(
      client(), {{"type", "lto"}, {"track_id", track_id_}, {"options", {{"nodes", 200}}}});
  EXPECT_EQ(waitForTerminal(client(), job["id"].get<std::int64_t>())["state"], "succeeded");
}

}  // namespace
}  // namespace pitwall::testing
