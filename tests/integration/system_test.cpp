// Tokens, the event-stream cap, /metrics, /openapi.json, /healthz and unknown routes.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "api/routes.hpp"
#include "tests/integration/server_fixture.hpp"

namespace pitwall::testing {
namespace {

class SystemTest : public ServerTest {};

TEST_F(SystemTest, WritesNeedTheBearerTokenReadsStayOpen) {
  start({}, {{"PITWALL_TOKENS", "secret"}});
  const httplib::MultipartFormDataItems fsg = {
      {"file", readFsg(), "FSG.yaml", "application/x-yaml"}};

  const auto anonymous = client().Post("/v1/tracks", fsg);
  EXPECT_TRUE(isProblem(anonymous, 401, "unauthorized"));
  ASSERT_TRUE(anonymous);
  EXPECT_EQ(anonymous->get_header_value("WWW-Authenticate").rfind("Bearer", 0), 0u)
      << anonymous->get_header_value("WWW-Authenticate");
  EXPECT_TRUE(isProblem(client().Post("/v1/tracks", {{"Authorization", "Bearer wrong"}}, fsg), 401,
                        "unauthorized"));
  EXPECT_TRUE(isProblem(
      client().Post("/v1/jobs", json{{"type", "lto"}, {"track_id", 1}}.dump(), "application/json"),
      401, "unauthorized"));
  EXPECT_TRUE(isProblem(client().Post("/v1/jobs/1/cancel"), 401, "unauthorized"));

  auto authorized = makeClient(port());
  authorized->set_bearer_token_auth("secret");
  const auto created = authorized->Post("/v1/tracks", fsg);
  ASSERT_TRUE(created && created->status == 201) << describe(created);

  // Reads without a token; only the authorised upload is there.
  EXPECT_EQ(listItems(client(), "/v1/tracks").size(), 1u);
  const auto one = client().Get("/v1/tracks/" + std::to_string(bodyJson(created)["id"].get<int>()));
  EXPECT_TRUE(one && one->status == 200) << describe(one);
  EXPECT_TRUE(client().Get("/healthz"));
  // Tokens are never logged.
  EXPECT_EQ(server().stderrText().find("secret"), std::string::npos) << server().stderrText();
}

TEST_F(SystemTest, ReadsNeedATokenWhenConfigured) {
  start({"--reads-need-token"}, {{"PITWALL_TOKENS", "a,b"}});
  EXPECT_TRUE(isProblem(client().Get("/v1/tracks"), 401, "unauthorized"));
  EXPECT_TRUE(isProblem(client().Get("/v1/compare?a=1&b=2"), 401, "unauthorized"));
  EXPECT_TRUE(isProblem(client().Get("/openapi.json"), 401, "unauthorized"));
  const auto r = client().Get("/v1/tracks", {{"Authorization", "Bearer b"}});
  EXPECT_TRUE(r && r->status == 200) << describe(r);
  // The page's static files load without one (they then send it with every API call).
  const auto page = client().Get("/");
  ASSERT_TRUE(page && page->status == 200) << describe(page);
  EXPECT_NE(page->body.find("<title>Pitwall</title>"), std::string::npos);
  const auto script = client().Get("/js/app.js");
  EXPECT_TRUE(script && script->status == 200) << describe(script);
}

TEST_F(SystemTest, EventStreamsPastTheCapGet503WithRetryAfter) {
  start({"--max-streams", "1"});
  const json track = uploadFsg(client());
  const json job = submitJob(
      client(), {{"type", "lto"}, {"track_id", track["id"]}, {"options", {{"nodes", 4000}}}});
  const std::int64_t id = job["id"].get<std::int64_t>();
  const std::string events = "/v1/jobs/" + std::to_string(id) + "/events";

  // The first stream stays open (reading) until told to stop.
  std::atomic<bool> first_open{false}, stop{false};
  std::thread first([&] {
    readEvents(port(), id, std::nullopt, [&](const SseEvent&) {
      first_open = true;
      return !stop.load();
    });
  });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!first_open && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(first_open);

  const auto second = client().Get(events);
  EXPECT_TRUE(isProblem(second, 503, "too_many_streams"));
  ASSERT_TRUE(second);
  EXPECT_FALSE(second->get_header_value("Retry-After").empty());
  // Other requests are served meanwhile.
  const auto other = client().Get("/v1/jobs/" + std::to_string(id));
  EXPECT_TRUE(other && other->status == 200) << describe(other);

  // Once the first stream is closed its slot is free again.
  stop = true;
  first.join();
  const auto cancel = client().Post("/v1/jobs/" + std::to_string(id) + "/cancel");
  EXPECT_TRUE(cancel && cancel->status == 202) << describe(cancel);
  int status = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until) {
    const SseStream again = readEvents(port(), id);
    status = again.status;
    if (status == 200) {
      ASSERT_FALSE(again.events.empty());
      EXPECT_EQ(again.events.back().event, "cancelled");
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(status, 200);
}

TEST_F(SystemTest, MetricsArePrometheusText) {
  start();
  const json track = uploadFsg(client());
  const json job = runLto(track["id"].get<std::int64_t>());
  EXPECT_EQ(job["state"], "succeeded");
  const auto r = client().Get("/metrics");
  ASSERT_TRUE(r && r->status == 200) << describe(r);
  EXPECT_EQ(r->get_header_value("Content-Type").rfind("text/plain", 0), 0u);
  const std::string& m = r->body;
  EXPECT_NE(m.find("# TYPE pitwall_queue_depth gauge\n"), std::string::npos) << m;
  EXPECT_NE(m.find("\npitwall_queue_depth 0\n"), std::string::npos) << m;
  for (const char* state : {"queued", "running", "failed", "cancelled"}) {
    EXPECT_NE(m.find(std::string("\npitwall_jobs{state=\"") + state + "\"} 0\n"), std::string::npos)
        << state << "\n"
        << m;
  }
  EXPECT_NE(m.find("\npitwall_jobs{state=\"succeeded\"} 1\n"), std::string::npos) << m;
  EXPECT_NE(m.find("\npitwall_job_duration_seconds_count{type=\"lto\"} 1\n"), std::string::npos)
      << m;
  // Every sample line is `name{labels} value`.
  std::istringstream lines(m);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    EXPECT_EQ(line.rfind("pitwall_", 0), 0u) << line;
    const std::string value = line.substr(line.rfind(' ') + 1);
    EXPECT_NO_THROW((void)std::stod(value)) << line;
  }
}

TEST_F(SystemTest, OpenApiListsEveryRoute) {
  start();
  const auto r = client().Get("/openapi.json");
  ASSERT_TRUE(r && r->status == 200) << describe(r);
  const json doc = bodyJson(r);
  EXPECT_EQ(doc["openapi"].get<std::string>().rfind("3.", 0), 0u);
  const json& paths = doc["paths"];
  std::size_t operations = 0;
  for (const api::Route& route : api::apiRoutes()) {
    std::string method = route.method;
    for (char& ch : method) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    ASSERT_TRUE(paths.contains(route.openapi_path)) << route.openapi_path;
    EXPECT_TRUE(paths[route.openapi_path].contains(method)) << method << " " << route.openapi_path;
    ++operations;
  }
  std::size_t documented = 0;
  for (const auto& [path, ops] : paths.items()) documented += ops.size();
  EXPECT_EQ(documented, operations);
  EXPECT_GE(operations, 18u);
}

TEST_F(SystemTest, HealthzAnswersOk) {
  start({"--workers", "3"});
  const auto r = client().Get("/healthz");
  ASSERT_TRUE(r && r->status == 200) << describe(r);
  const json h = bodyJson(r);
  EXPECT_EQ(h["status"], "ok");
  EXPECT_EQ(h["workers"], 3);
  EXPECT_GE(h["schema_version"].get<int>(), 1);
}

TEST_F(SystemTest, UnknownRouteIs404Problem) {
  start();
  EXPECT_TRUE(isProblem(client().Get("/v1/nope"), 404, "not_found"));
  EXPECT_TRUE(isProblem(client().Get("/v1/tracks/abc"), 404, "not_found"));
  EXPECT_TRUE(isProblem(client().Post("/v1/nope", "{}", "application/json"), 404, "not_found"));
}

}  // namespace
}  // namespace pitwall::testing
