// Issue 28 #3, #5 (options and workers): job admission never builds a track in the server, a
// job's options are bounded by what a worker can do, and a worker is held to its memory.
// Before the change (1f7c970): a job on a stored 49 km, 100 000-point circle 1 m wide took 5.5 s
// and ~400 MB in the HTTP thread before its 422, eight at once 1.8 GB with seven other requests
// answered 500; max_cpu_time_s 3600 was accepted under a 900 s job limit, nodes 20000 under any
// worker, and workers had no memory limit.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "storage/sqlite_database.hpp"
#include "tests/integration/memory_bounds.hpp"
#include "tests/integration/server_fixture.hpp"
#include "tests/integration/track_csv.hpp"

namespace pitwall::testing {
namespace {

class JobLimitsTest : public ServerTest {
 protected:
  std::int64_t upload(const std::string& csv) {
    const auto r = client().Post("/v1/tracks?filename=circle.csv", csv, "text/csv");
    EXPECT_TRUE(r && r->status == 201) << describe(r);
    return r && r->status == 201 ? bodyJson(r)["id"].get<std::int64_t>() : 0;
  }
};

TEST_F(JobLimitsTest, ATrackTooNarrowForTheCarIsRefusedFromItsStoredFacts) {
  start({"--parse-time-limit", "120"});
  const std::int64_t track = upload(ringCsv(100000, 49000, 1.0));
  ASSERT_GT(track, 0);
  const double before = processMemory(server().pid()).peak_mib;
  std::vector<std::thread> threads;
  std::atomic<int> refused{0}, healthy{0};
  for (int i = 0; i < 8; ++i) {
    threads.emplace_back([&] {
      auto c = makeClient(port());
      const auto r = postJob(*c, {{"type", "lto"}, {"track_id", track}});
      if (!isProblem(r, 422, "track_too_narrow")) {
        ADD_FAILURE() << describe(r);
        return;
      }
      const json p = bodyJson(r);
      EXPECT_EQ(p["code"], "too_narrow");
      EXPECT_EQ(p["field"], "vehicle_id");
      EXPECT_TRUE(p["index"].is_number_integer()) << p;
      EXPECT_NE(p["detail"].get<std::string>().find("1.00 m wide (its narrowest point), narrower "
                                                    "than the car with its edge margins (1.70 m)"),
                std::string::npos)
          << p;
      ++refused;
    });
    threads.emplace_back([&] {
      auto c = makeClient(port());
      const auto r = c->Get("/healthz");
      if (r && r->status == 200) ++healthy;
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(refused, 8);
  EXPECT_EQ(healthy, 8);
  const double after = processMemory(server().pid()).peak_mib;
  EXPECT_LT(after - before, 30 + kSanitizerSlackMib) << before << " -> " << after << " MiB";
  EXPECT_TRUE(listItems(client(), "/v1/jobs").empty());
}

TEST_F(JobLimitsTest, ATrackStoredBeforeItsNarrowestPointWasIsSummarizedOnceInTheParser) {
  start();
  const std::int64_t track = upload(ringCsv(200, 300, 1.0));
  {
    // As a build before schema version 7 stored it.
    storage::SqliteDatabase db(server().dbPath());
    db.execute("UPDATE tracks SET facts = json_remove(facts, '$.narrowest')");
  }
  const auto r = postJob(client(), {{"type", "lto"}, {"track_id", track}});
  ASSERT_TRUE(isProblem(r, 422, "track_too_narrow")) << describe(r);
  EXPECT_NE(bodyJson(r)["detail"].get<std::string>().find("narrower than the car"),
            std::string::npos);
  storage::SqliteDatabase db(server().dbPath());
  storage::Statement st =
      db.prepare("SELECT json_extract(facts, '$.narrowest.width_m') FROM tracks");
  ASSERT_TRUE(st.step());
  EXPECT_NEAR(st.columnDouble(0), 1.0, 1e-6) << "the facts were completed and stored";
}

TEST_F(JobLimitsTest, OptionsAreBoundedByTheJobTimeLimitAndTheWorkersMemory) {
  start({"--job-time-limit", "120", "--worker-memory-mb", "1024"});
  const std::int64_t fsg = uploadFsg(client())["id"].get<std::int64_t>();
  const auto cpu = postJob(
      client(), {{"type", "lto"}, {"track_id", fsg}, {"options", {{"max_cpu_time_s", 3600}}}});
  ASSERT_TRUE(isProblem(cpu, 400, "invalid_field")) << describe(cpu);
  EXPECT_EQ(bodyJson(cpu)["field"], "options.max_cpu_time_s");
  EXPECT_NE(bodyJson(cpu)["detail"].get<std::string>().find("at most 120 s"), std::string::npos);
  EXPECT_NE(bodyJson(cpu)["detail"].get<std::string>().find("--job-time-limit"), std::string::npos);
  // What a job without the option stores is what can run.
  const auto defaults = client().Get("/v1/job-options");
  ASSERT_TRUE(defaults && defaults->status == 200);
  EXPECT_EQ(bodyJson(defaults)["lto"]["max_cpu_time_s"], 120.0);

  const auto nodes =
      postJob(client(), {{"type", "lto"}, {"track_id", fsg}, {"options", {{"nodes", 20000}}}});
  ASSERT_TRUE(isProblem(nodes, 400, "invalid_field")) << describe(nodes);
  EXPECT_EQ(bodyJson(nodes)["field"], "options.nodes");
  const std::string detail = bodyJson(nodes)["detail"];
  EXPECT_NE(detail.find("1024 MiB (the server's --worker-memory-mb)"), std::string::npos) << detail;
  EXPECT_NE(detail.find("at most 9624 nodes"), std::string::npos) << detail;
  // Euler needs half the memory per node: 20000 nodes fit there.
  const auto euler = postJob(
      client(),
      {{"type", "lto"}, {"track_id", fsg}, {"options", {{"nodes", 20000}, {"scheme", "euler"}}}});
  EXPECT_TRUE(euler && euler->status == 202) << describe(euler);
  if (euler && euler->status == 202) {
    client().Post("/v1/jobs/" + std::to_string(bodyJson(euler)["id"].get<int>()) + "/cancel");
  }

  // The default grid of a 49 km track (16 333 nodes at 3 m) does not fit 1024 MiB either.
  const std::int64_t long_track = upload(ringCsv(16000, 49000, 4.0));
  const auto big = postJob(client(), {{"type", "lto"}, {"track_id", long_track}});
  ASSERT_TRUE(isProblem(big, 422, "exceeds_worker_limits")) << describe(big);
  EXPECT_EQ(bodyJson(big)["field"], "options.nodes");
  EXPECT_EQ(bodyJson(big)["limit_mib"], 1024);
  EXPECT_EQ(bodyJson(big)["max_nodes"], 9624);
}

TEST_F(JobLimitsTest, AWorkerIsHeldToItsMemoryAndTheJobFailsNamingTheLimit) {
  start({"--worker-memory-mb", "512", "--workers", "1"});
  const std::int64_t fsg = uploadFsg(client())["id"].get<std::int64_t>();
  // A job queued by a build that did not bound the grid: 20 000 nodes need about 1.3 GB.
  {
    storage::SqliteDatabase db(server().dbPath());
    db.execute(
        "INSERT INTO jobs (type, state, track_id, vehicle_id, options, max_attempts, created_at) "
        "VALUES ('lto', 'queued', " +
        std::to_string(fsg) +
        ", 1, '{\"scheme\":\"hermite-simpson\",\"refine\":true,\"nodes\":20000,"
        "\"vx_max_mps\":null,\"max_iterations\":1000,\"tolerance\":1e-6,\"max_cpu_time_s\":600}', "
        "3, '2026-12-23T00:00:00.000Z')");
  }
  client().Post("/v1/jobs/999/cancel");  // any request that wakes the supervisor
  const json running = waitForJob(client(), 1, [](const json& j) {
    return j.value("state", "") == "running" && j["worker_pid"].is_number();
  });
  const pid_t worker = running["worker_pid"].get<pid_t>();
  const std::string limits = readTextFile("/proc/" + std::to_string(worker) + "/limits");
#if !defined(__SANITIZE_ADDRESS__)
  EXPECT_NE(limits.find("Max address space         " + std::to_string(512LL << 20)),
            std::string::npos)
      << limits;
#endif
  const json done = waitForTerminal(client(), 1);
  EXPECT_EQ(done["state"], "failed") << done;
  EXPECT_EQ(done["attempts"], 1) << "a job larger than the worker is not retried";
  EXPECT_NE(done["error"].get<std::string>().find("512 MiB"), std::string::npos) << done;
  EXPECT_NE(done["error"].get<std::string>().find("--worker-memory-mb"), std::string::npos) << done;
  const auto health = client().Get("/healthz");
  EXPECT_TRUE(health && health->status == 200);
}

}  // namespace
}  // namespace pitwall::testing
