// Issue 28 #9: secrets stay in the server. Tokens (PITWALL_TOKENS) and the database URL
// (PITWALL_DB) are read at start and removed from its environment; workers get only the
// variables they need and the database on stdin, track parsers (which read untrusted uploads)
// no credentials at all; logs print neither. Before the change (1f7c970) every worker and parser
// had PITWALL_TOKENS in /proc/PID/environ, and on PostgreSQL PITWALL_DB with its password.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "tests/integration/server_fixture.hpp"
#include "tests/integration/track_csv.hpp"
#include "tests/service/postgres_test_server.hpp"

namespace pitwall::testing {
namespace {

// 99 000 points: about a second in the parser, long enough to read its /proc.
std::string slowCircleCsv() {
  const int n = 99000;
  return centerlineCsv(n, [n](int i, double& x, double& y) {
    x = 4000 * std::cos(2 * kPi * i / n);
    y = 4000 * std::sin(2 * kPi * i / n);
  });
}

class SecretsTest : public ServerTest {
 protected:
  // The environment and command line of the track parser while it parses an upload.
  std::string parserView(const httplib::Headers& auth) {
    std::string seen;
    std::thread upload([&] {
      auto c = makeClient(port());
      const auto r = c->Post("/v1/tracks?filename=slow.csv", auth, slowCircleCsv(), "text/csv");
      EXPECT_TRUE(r && r->status == 201) << describe(r);
    });
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (seen.empty() && std::chrono::steady_clock::now() < deadline) {
      for (const pid_t parser : childProcesses(server().pid(), "--parse-track")) {
        seen = processEnvironment(parser) +
               readTextFile("/proc/" + std::to_string(parser) + "/cmdline");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    upload.join();
    EXPECT_FALSE(seen.empty()) << "no parser process seen";
    return seen;
  }

  // The environment and command line of the worker of an LTO job.
  std::string workerView(std::int64_t track, const httplib::Headers& auth) {
    const auto r = client().Post(
        "/v1/jobs", auth,
        json{{"type", "lto"}, {"track_id", track}, {"options", {{"nodes", 1500}}}}.dump(),
        "application/json");
    EXPECT_TRUE(r && r->status == 202) << describe(r);
    const json running = waitForJob(client(), bodyJson(r)["id"].get<std::int64_t>(),
                                    [](const json& j) { return j["worker_pid"].is_number(); });
    const std::string pid = std::to_string(running["worker_pid"].get<int>());
    std::string view = processEnvironment(running["worker_pid"].get<pid_t>()) +
                       readTextFile("/proc/" + pid + "/cmdline");
    waitForTerminal(client(), running["id"].get<std::int64_t>());
    return view;
  }
};

TEST_F(SecretsTest, TokensReachNeitherTheEnvironmentNorTheChildrenNorTheLog) {
  start({"--workers", "1"}, {{"PITWALL_TOKENS", "tok-alpha-s3cret,tok-beta-s3cret"}});
  const httplib::Headers auth = {{"Authorization", "Bearer tok-alpha-s3cret"},
                                 {"Idempotency-Key", "idem-key-s3cret"}};
  EXPECT_EQ(processEnvironment(server().pid()).find("s3cret"), std::string::npos)
      << "the server's own environment still holds the tokens";
  const std::string parser = parserView(auth);
  EXPECT_EQ(parser.find("s3cret"), std::string::npos) << parser;
  EXPECT_EQ(parser.find("PITWALL_"), std::string::npos) << parser;
  const std::int64_t track = listItems(client(), "/v1/tracks")[0]["id"].get<std::int64_t>();
  const std::string worker = workerView(track, auth);
  EXPECT_EQ(worker.find("s3cret"), std::string::npos) << worker;
  EXPECT_NE(worker.find("PATH="), std::string::npos) << "the system's own variables stay";
  // A refused token and a reused key are answered, and neither is written to the log.
  client().Post("/v1/jobs", {{"Authorization", "Bearer tok-wrong-s3cret"}}, "{}",
                "application/json");
  client().Post("/v1/jobs", auth, json{{"type", "lto"}, {"track_id", track}}.dump(),
                "application/json");
  EXPECT_EQ(server().stderrText().find("s3cret"), std::string::npos) << server().stderrText();
  expectAliveWithin(200);
}

TEST_F(SecretsTest, ThePostgresPasswordStaysInTheServer) {
  if (PostgresTestServer::optedOut()) GTEST_SKIP() << "PITWALL_SKIP_POSTGRES_TESTS=1";
  PostgresTestServer postgres;
  // Trust authentication ignores the password; what matters is where its text goes.
  std::string url = postgres.url();
  url.replace(url.find("pitwall@"), 8, "pitwall:pg-s3cret-pw@");
  ServerLaunch launch;
  launch.binary = PITWALL_SERVER_BINARY;
  launch.data_dir = dir_.path();
  launch.pass_db = false;
  launch.args = {"--workers", "1"};
  launch.env = {{"PITWALL_DB", url}};
  server_ = std::make_unique<ServerProcess>(launch);
  client_ = makeClient(server_->port());
  EXPECT_EQ(processEnvironment(server().pid()).find("s3cret"), std::string::npos);
  const std::string parser = parserView({});
  EXPECT_EQ(parser.find("s3cret"), std::string::npos) << parser;
  EXPECT_EQ(parser.find("PITWALL_DB"), std::string::npos) << parser;
  const std::int64_t track = listItems(client(), "/v1/tracks")[0]["id"].get<std::int64_t>();
  const std::string worker = workerView(track, {});
  EXPECT_EQ(worker.find("s3cret"), std::string::npos) << worker;
  const json done = listItems(client(), "/v1/jobs")[0];
  EXPECT_EQ(done["state"], "succeeded") << done << "\n" << server().stderrText();
  EXPECT_EQ(readTextFile(dir_.path() + "/server-1.stdout").find("s3cret"), std::string::npos);
  EXPECT_EQ(server().stderrText().find("s3cret"), std::string::npos) << server().stderrText();
  expectAliveWithin(200);
}

}  // namespace
}  // namespace pitwall::testing
