// LTO and sim jobs end to end: progress stream, race-line formats, sim log, cancel, idempotency.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <iostream>
#include <thread>
#include <vector>

#include "tests/integration/server_fixture.hpp"

namespace pitwall::testing {
namespace {

class JobsTest : public FsgServerTest {
 protected:
  // A succeeded LTO job on FSG (asserted).
  json succeededLto() {
    const json job = runLto(track_id_);
    EXPECT_EQ(job.value("state", ""), "succeeded") << job.dump();
    return job;
  }
};

TEST_F(JobsTest, LtoJobStreamsIterationEventsToTheFinalEventAndResumesFromLastEventId) {
  const auto r =
      postJob(client(), {{"type", "lto"}, {"track_id", track_id_}, {"options", {{"nodes", 300}}}});
  ASSERT_TRUE(r && r->status == 202) << describe(r);
  const json created = bodyJson(r);
  const std::int64_t id = created["id"].get<std::int64_t>();
  EXPECT_EQ(r->get_header_value("Location"), "/v1/jobs/" + std::to_string(id));
  EXPECT_EQ(created["type"], "lto");
  EXPECT_TRUE(created["state"] == "queued" || created["state"] == "running") << created.dump();

  const SseStream all = readEvents(port(), id);
  EXPECT_EQ(all.status, 200);
  EXPECT_EQ(all.content_type, "text/event-stream");
  EXPECT_TRUE(all.ended_by_server);
  ASSERT_GE(all.events.size(), 4u);
  // id: on every event, consecutive from 1.
  for (std::size_t i = 0; i < all.events.size(); ++i) {
    ASSERT_TRUE(all.events[i].id.has_value()) << "event " << i << " has no id";
    EXPECT_EQ(*all.events[i].id, static_cast<std::int64_t>(i + 1));
    EXPECT_TRUE(json::accept(all.events[i].data)) << all.events[i].data;
  }
  EXPECT_EQ(all.events.front().event, "queued");
  EXPECT_EQ(all.events[1].event, "started");
  // Iterations count as the result does: one more per event, except that a new solve (a
  // refined grid) starts at its iterate 0 with the number the solve before it ended with.
  int events = 0;
  int iteration = 0;
  double progress = 0.0;
  for (const SseEvent& e : all.events) {
    if (e.event != "iteration") continue;
    const json data = json::parse(e.data);
    const int solve_iteration = data["solve_iteration"].get<int>();
    const int expected = events == 0 || solve_iteration == 0 ? iteration : iteration + 1;
    EXPECT_EQ(data["iteration"].get<int>(), expected) << e.data;
    EXPECT_TRUE(data.contains("objective") && data.contains("inf_pr")) << e.data;
    EXPECT_GE(data["grid"].get<int>(), 0) << e.data;
    EXPECT_GE(data["progress"].get<double>(), progress) << "the bar moved back: " << e.data;
    progress = data["progress"].get<double>();
    iteration = data["iteration"].get<int>();
    ++events;
  }
  EXPECT_GT(events, 3);
  const SseEvent& last = all.events.back();
  EXPECT_EQ(last.event, "succeeded");
  const json outcome = json::parse(last.data);
  EXPECT_EQ(outcome["state"], "succeeded");
  EXPECT_EQ(outcome["iterations"].get<int>(), iteration) << last.data;
  EXPECT_GT(outcome["lap_time_s"].get<double>(), 10.0);

  // Resume in the middle: exactly the events after K, nothing twice, nothing lost.
  const std::int64_t k = *all.events[all.events.size() / 2].id;
  const SseStream rest = readEvents(port(), id, k);
  EXPECT_EQ(rest.status, 200);
  ASSERT_EQ(rest.events.size(), all.events.size() - static_cast<std::size_t>(k));
  for (std::size_t i = 0; i < rest.events.size(); ++i) {
    const SseEvent& want = all.events[static_cast<std::size_t>(k) + i];
    EXPECT_EQ(rest.events[i].id, want.id);
    EXPECT_EQ(rest.events[i].event, want.event);
    EXPECT_EQ(rest.events[i].data, want.data);
  }
  // After the final event there is nothing more, and the stream still ends.
  const SseStream none = readEvents(port(), id, *last.id);
  EXPECT_EQ(none.status, 200);
  EXPECT_TRUE(none.events.empty());
  EXPECT_TRUE(none.ended_by_server);

  const json job = getJob(client(), id);
  EXPECT_EQ(job["state"], "succeeded");
  EXPECT_EQ(job["attempts"], 1);
  EXPECT_DOUBLE_EQ(job["progress"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(job["result"]["lap_time_s"].get<double>(), outcome["lap_time_s"].get<double>());
  EXPECT_FALSE(job["started_at"].is_null());
  EXPECT_FALSE(job["finished_at"].is_null());
}

TEST_F(JobsTest, BadLastEventIdIs400) {
  const json job = submitJob(
      client(), {{"type", "lto"}, {"track_id", track_id_}, {"options", {{"nodes", 300}}}});
  const std::string events = "/v1/jobs/" + std::to_string(job["id"].get<int>()) + "/events";
  EXPECT_TRUE(isProblem(client().Get(events, {{"Last-Event-ID", "abc"}}), 400, "invalid_header"));
  // strtoll took these: a sign, and 20 digits clamped to INT64_MAX (a stream resumed after an
  // event that cannot exist).
  for (const char* bad : {"+5", "99999999999999999999"}) {
    EXPECT_TRUE(isProblem(client().Get(events, {{"Last-Event-ID", bad}}), 400, "invalid_header"))
        << bad;
  }
  EXPECT_TRUE(isProblem(client().Get(events + "?last_event_id=-1"), 400, "invalid_header"));
  EXPECT_TRUE(isProblem(client().Get("/v1/jobs/999/events"), 404, "not_found"));
}

TEST_F(JobsTest, RaceLineInEveryFormatWithEtagAndNotModified) {
  const json job = succeededLto();
  const std::string base = "/v1/jobs/" + std::to_string(job["id"].get<int>()) + "/raceline";

  const auto tum = client().Get(base + "?format=tum");
  ASSERT_TRUE(tum && tum->status == 200) << describe(tum);
  EXPECT_EQ(tum->get_header_value("Content-Type"), "text/csv");
  EXPECT_NE(tum->body.find("# s_m; x_m; y_m; psi_rad; kappa_radpm; vx_mps; ax_mps2"),
            std::string::npos)
      << tum->body.substr(0, 300);
  std::size_t rows = 0;
  for (std::size_t p = 0; (p = tum->body.find('\n', p)) != std::string::npos; ++p) ++rows;
  EXPECT_GT(rows, 300u);  // N + 1 nodes plus the repeated first row

  const auto csv = client().Get(base + "?format=csv");
  ASSERT_TRUE(csv && csv->status == 200) << describe(csv);
  EXPECT_EQ(csv->get_header_value("Content-Type"), "text/csv");
  EXPECT_NE(csv->body, tum->body);

  const auto js = client().Get(base + "?format=json");
  ASSERT_TRUE(js && js->status == 200) << describe(js);
  EXPECT_EQ(js->get_header_value("Content-Type"), "application/json");
  const json line = bodyJson(js);
  EXPECT_TRUE(line.is_object()) << js->body.substr(0, 300);

  // The same files through Accept; no preference means TUM, what the car reads.
  const auto accept_json = client().Get(base, {{"Accept", "application/json"}});
  ASSERT_TRUE(accept_json && accept_json->status == 200) << describe(accept_json);
  EXPECT_EQ(accept_json->body, js->body);
  const auto accept_csv = client().Get(base, {{"Accept", "text/csv"}});
  ASSERT_TRUE(accept_csv && accept_csv->status == 200) << describe(accept_csv);
  EXPECT_EQ(accept_csv->body, csv->body);
  const auto plain = client().Get(base);
  ASSERT_TRUE(plain && plain->status == 200) << describe(plain);
  EXPECT_EQ(plain->body, tum->body);

  // Content-hash ETags: one per representation, and If-None-Match gives 304 without a body.
  const std::string etag = tum->get_header_value("ETag");
  ASSERT_FALSE(etag.empty());
  EXPECT_EQ(etag.front(), '"');
  EXPECT_NE(etag, csv->get_header_value("ETag"));
  EXPECT_NE(etag, js->get_header_value("ETag"));
  const auto not_modified = client().Get(base + "?format=tum", {{"If-None-Match", etag}});
  ASSERT_TRUE(not_modified) << describe(not_modified);
  EXPECT_EQ(not_modified->status, 304);
  EXPECT_TRUE(not_modified->body.empty());
  const auto changed = client().Get(base + "?format=tum", {{"If-None-Match", "\"other\""}});
  ASSERT_TRUE(changed && changed->status == 200) << describe(changed);
  EXPECT_EQ(changed->body, tum->body);

  EXPECT_TRUE(isProblem(client().Get(base + "?format=xml"), 400, "invalid_parameter"));
}

TEST_F(JobsTest, TrackRaceLineForAVehicleIsTheNewestSucceededLine) {
  const std::string path = "/v1/tracks/" + std::to_string(track_id_) + "/raceline";
  EXPECT_TRUE(isProblem(client().Get(path + "?vehicle_id=1"), 404, "no_result"));

  const json job = succeededLto();
  const auto r = client().Get(path + "?vehicle_id=1");
  ASSERT_TRUE(r && r->status == 200) << describe(r);
  EXPECT_EQ(r->get_header_value("X-Pitwall-Job-Id"), std::to_string(job["id"].get<int>()));
  const auto from_job =
      client().Get("/v1/jobs/" + std::to_string(job["id"].get<int>()) + "/raceline?format=tum");
  ASSERT_TRUE(from_job && from_job->status == 200) << describe(from_job);
  EXPECT_EQ(r->body, from_job->body);
  EXPECT_EQ(r->get_header_value("ETag"), from_job->get_header_value("ETag"));
  const auto same =
      client().Get(path + "?vehicle_id=1", {{"If-None-Match", r->get_header_value("ETag")}});
  ASSERT_TRUE(same) << describe(same);
  EXPECT_EQ(same->status, 304);

  // Another car has no line on this track yet.
  EXPECT_TRUE(isProblem(client().Get(path + "?vehicle_id=77"), 404, "no_result"));
  EXPECT_TRUE(isProblem(client().Get("/v1/tracks/999/raceline?vehicle_id=1"), 404, "not_found"));
}

TEST_F(JobsTest, SimJobOnTheRaceLineStoresItsLogAndResult) {
  const json lto = succeededLto();
  const auto r = postJob(
      client(), {{"type", "sim"}, {"lto_job_id", lto["id"]}, {"options", {{"max_time_s", 30.0}}}});
  ASSERT_TRUE(r && r->status == 202) << describe(r);
  const json created = bodyJson(r);
  EXPECT_EQ(created["type"], "sim");
  EXPECT_EQ(created["track_id"], track_id_);
  EXPECT_EQ(created["lto_job_id"], lto["id"]);

  const json job = waitForTerminal(client(), created["id"].get<std::int64_t>());
  // The closed loop is not robust on FSG yet (docs/mpc.md): the car may leave the track. The
  // job must still end with an honest outcome, a result summary and the log.
  const std::string state = job.value("state", "");
  std::cout << "sim job outcome: " << state << ", " << job["error"].dump() << "\n";
  ASSERT_TRUE(state == "succeeded" || state == "failed") << job.dump();
  if (state == "failed") {
    ASSERT_TRUE(job["error"].is_string()) << job.dump();
    EXPECT_EQ(job["error"].get<std::string>().rfind("simulation ", 0), 0u) << job.dump();
  }
  ASSERT_TRUE(job["result"].is_object()) << job.dump();
  if (state == "succeeded") {
    // One simulated lap, listed with the LTO lap for the nightly comparison.
    ASSERT_EQ(job["result"]["lap_times_s"].size(), 1u) << job.dump();
    EXPECT_GT(job["result"]["lap_times_s"][0].get<double>(), 10.0);
    const json laps = listItems(client(), "/v1/lap-times?track_id=" + std::to_string(track_id_));
    ASSERT_EQ(laps.size(), 2u) << laps.dump();
    EXPECT_EQ(laps[0]["type"], "sim");
    EXPECT_EQ(laps[1]["type"], "lto");
  }
  EXPECT_TRUE(job["result"].contains("status")) << job.dump();
  EXPECT_TRUE(job["result"].contains("solve_ms")) << job.dump();
  // Its solve times depend on which copy of the QP solver ran (docs/mpc.md), so it says which.
  const std::string kernel = job["result"].value("qp_kernel", "");
  EXPECT_TRUE(kernel == "generic" || kernel == "avx2") << job.dump();

  const SseStream events = readEvents(port(), job["id"].get<std::int64_t>());
  ASSERT_FALSE(events.events.empty());
  EXPECT_EQ(events.events.back().event, state);

  const auto log = client().Get("/v1/jobs/" + std::to_string(job["id"].get<int>()) + "/log");
  ASSERT_TRUE(log && log->status == 200) << describe(log);
  EXPECT_EQ(log->get_header_value("Content-Type"), "text/csv");
  const std::string header = log->body.substr(0, log->body.find('\n'));
  EXPECT_NE(header.find("time"), std::string::npos) << header;
  EXPECT_GT(std::count(log->body.begin(), log->body.end(), '\n'), 2);

  // A sim job has no race line, an LTO job no log.
  EXPECT_TRUE(
      isProblem(client().Get("/v1/jobs/" + std::to_string(job["id"].get<int>()) + "/raceline"), 404,
                "not_found"));
  EXPECT_TRUE(isProblem(client().Get("/v1/jobs/" + std::to_string(lto["id"].get<int>()) + "/log"),
                        404, "not_found"));
}

TEST_F(JobsTest, SimJobNeedsASucceededLtoJob) {
  const json queued = submitJob(
      client(), {{"type", "lto"}, {"track_id", track_id_}, {"options", {{"nodes", 4000}}}});
  const auto r = postJob(client(), {{"type", "sim"}, {"lto_job_id", queued["id"]}});
  EXPECT_TRUE(isProblem(r, 409, "lto_not_succeeded")) << describe(r);
  EXPECT_EQ(bodyJson(r)["field"], "lto_job_id");
  const auto missing = postJob(client(), {{"type", "sim"}});
  EXPECT_TRUE(isProblem(missing, 400, "invalid_field"));
  EXPECT_EQ(bodyJson(missing)["field"], "lto_job_id");
}

TEST_F(JobsTest, CancelRunningJobEndsItCancelledWithAFinalEvent) {
  const json job = submitJob(
      client(), {{"type", "lto"}, {"track_id", track_id_}, {"options", {{"nodes", 4000}}}});
  const std::int64_t id = job["id"].get<std::int64_t>();
  httplib::Result cancel{nullptr, httplib::Error::Unknown};
  bool cancel_sent = false;
  const SseStream stream = readEvents(port(), id, std::nullopt, [&](const SseEvent& e) {
    if (e.event == "iteration" && !cancel_sent) {
      cancel_sent = true;
      cancel = makeClient(port())->Post("/v1/jobs/" + std::to_string(id) + "/cancel");
    }
    return true;
  });
  ASSERT_TRUE(cancel_sent) << "the job ended before its first iteration event";
  ASSERT_TRUE(cancel && cancel->status == 202) << describe(cancel);
  EXPECT_TRUE(bodyJson(cancel)["cancel_requested"].get<bool>());
  EXPECT_TRUE(stream.ended_by_server);
  ASSERT_FALSE(stream.events.empty());
  EXPECT_EQ(stream.events.back().event, "cancelled");
  EXPECT_EQ(json::parse(stream.events.back().data)["state"], "cancelled");

  const json after = getJob(client(), id);
  EXPECT_EQ(after["state"], "cancelled");
  EXPECT_FALSE(after["finished_at"].is_null());
  EXPECT_TRUE(
      isProblem(client().Get("/v1/jobs/" + std::to_string(id) + "/raceline"), 404, "no_result"));
  // Finished: nothing to cancel any more.
  EXPECT_TRUE(
      isProblem(client().Post("/v1/jobs/" + std::to_string(id) + "/cancel"), 409, "job_finished"));
  EXPECT_TRUE(isProblem(client().Post("/v1/jobs/999/cancel"), 404, "not_found"));
}

TEST_F(JobsTest, CancelQueuedJobIsImmediate) {
  // One worker, busy with a long job: the second job waits in the queue.
  start({"--workers", "1"});
  const json busy = submitJob(
      client(), {{"type", "lto"}, {"track_id", track_id_}, {"options", {{"nodes", 4000}}}});
  const json waiting = submitJob(
      client(), {{"type", "lto"}, {"track_id", track_id_}, {"options", {{"nodes", 4000}}}});
  waitForFirstIteration(port(), busy["id"].get<std::int64_t>());
  EXPECT_EQ(getJob(client(), waiting["id"].get<std::int64_t>())["state"], "queued");
  const auto r = client().Post("/v1/jobs/" + std::to_string(waiting["id"].get<int>()) + "/cancel");
  ASSERT_TRUE(r && r->status == 200) << describe(r);
  EXPECT_EQ(bodyJson(r)["state"], "cancelled");
  const SseStream stream = readEvents(port(), waiting["id"].get<std::int64_t>());
  ASSERT_EQ(stream.events.size(), 2u);
  EXPECT_EQ(stream.events[1].event, "cancelled");
  EXPECT_EQ(getJob(client(), waiting["id"].get<std::int64_t>())["attempts"], 0);
}

TEST_F(JobsTest, IdempotencyKeyReplaysTheSameJobAndRefusesADifferentBody) {
  const json body = {{"type", "lto"}, {"track_id", track_id_}, {"options", {{"nodes", 300}}}};
  const httplib::Headers key = {{"Idempotency-Key", "nightly-2026-12-12-fsg"}};
  const auto first = postJob(client(), body, key);
  ASSERT_TRUE(first && first->status == 202) << describe(first);
  EXPECT_FALSE(first->has_header("Idempotent-Replayed"));
  const std::int64_t id = bodyJson(first)["id"].get<std::int64_t>();

  const auto again = postJob(client(), body, key);
  ASSERT_TRUE(again && again->status == 200) << describe(again);
  EXPECT_EQ(bodyJson(again)["id"], id);
  EXPECT_EQ(again->get_header_value("Idempotent-Replayed"), "true");
  EXPECT_EQ(again->get_header_value("Location"), "/v1/jobs/" + std::to_string(id));

  // The same request written differently (key order, a default spelled out) is the same request.
  const json spelled_out = {{"options", {{"nodes", 300}, {"max_iterations", 1000}}},
                            {"track_id", track_id_},
                            {"type", "lto"},
                            {"vehicle_id", 1}};
  const auto equivalent = postJob(client(), spelled_out, key);
  ASSERT_TRUE(equivalent && equivalent->status == 200) << describe(equivalent);
  EXPECT_EQ(bodyJson(equivalent)["id"], id);

  json different = body;
  different["options"]["nodes"] = 301;
  const auto reused = postJob(client(), different, key);
  EXPECT_TRUE(isProblem(reused, 422, "idempotency_key_reused"));
  EXPECT_EQ(bodyJson(reused)["job_id"], id);

  const auto other_key = postJob(client(), body, {{"Idempotency-Key", "another"}});
  ASSERT_TRUE(other_key && other_key->status == 202) << describe(other_key);
  EXPECT_NE(bodyJson(other_key)["id"], id);
  EXPECT_EQ(listItems(client(), "/v1/jobs").size(), 2u);
}

TEST_F(JobsTest, ConcurrentRetriesWithOneIdempotencyKeyCreateOneJob) {
  const json body = {{"type", "lto"}, {"track_id", track_id_}, {"options", {{"nodes", 300}}}};
  constexpr int kClients = 8;
  std::vector<std::thread> threads;
  std::vector<int> status(kClients, 0);
  std::vector<std::int64_t> ids(kClients, 0);
  for (int i = 0; i < kClients; ++i) {
    threads.emplace_back([&, i] {
      auto c = makeClient(port());
      const auto r = postJob(*c, body, {{"Idempotency-Key", "same-retry"}});
      if (!r) return;
      status[static_cast<std::size_t>(i)] = r->status;
      const json j = json::parse(r->body, nullptr, false);
      if (j.is_object() && j.contains("id")) ids[static_cast<std::size_t>(i)] = j["id"];
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(std::count(status.begin(), status.end(), 202), 1);
  EXPECT_EQ(std::count(status.begin(), status.end(), 200), kClients - 1);
  for (const std::int64_t id : ids) EXPECT_EQ(id, ids[0]);
  EXPECT_EQ(listItems(client(), "/v1/jobs").size(), 1u);
}

TEST_F(JobsTest, JobListFiltersAndPages) {
  const json a = submitJob(client(), {{"type", "lto"},
                                      {"track_id", track_id_},
                                      {"options", {{"nodes", 300}, {"max_iterations", 1}}}});
  const json b = submitJob(client(), {{"type", "lto"},
                                      {"track_id", track_id_},
                                      {"options", {{"nodes", 300}, {"max_iterations", 1}}}});
  waitForTerminal(client(), a["id"].get<std::int64_t>());
  waitForTerminal(client(), b["id"].get<std::int64_t>());
  const auto page = client().Get("/v1/jobs?limit=1");
  ASSERT_TRUE(page && page->status == 200) << describe(page);
  const json first = bodyJson(page);
  ASSERT_EQ(first["items"].size(), 1u);
  EXPECT_EQ(first["items"][0]["id"], b["id"]);
  ASSERT_TRUE(first["next_cursor"].is_string()) << first.dump();
  const json second =
      listItems(client(), "/v1/jobs?limit=1&cursor=" + first["next_cursor"].get<std::string>());
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0]["id"], a["id"]);
  EXPECT_EQ(listItems(client(), "/v1/jobs?type=sim").size(), 0u);
  EXPECT_EQ(listItems(client(), "/v1/jobs?type=lto&track_id=" + std::to_string(track_id_)).size(),
            2u);
  EXPECT_TRUE(isProblem(client().Get("/v1/jobs?state=done"), 400, "invalid_parameter"));
}

}  // namespace
}  // namespace pitwall::testing
