#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tests/integration/api_client.hpp"
#include "tests/integration/memory_bounds.hpp"
#include "tests/integration/server_process.hpp"

#ifndef PITWALL_SERVER_BINARY
#error "PITWALL_SERVER_BINARY must be defined"
#endif

namespace pitwall::testing {

// Each test gets its own data dir (database and server logs) and starts the real server in it;
// the server is killed when the test ends. start() again on the same dir is a restart.
class ServerTest : public ::testing::Test {
 protected:
  void start(std::vector<std::string> args = {},
             std::vector<std::pair<std::string, std::string>> env = {}) {
    server_.reset();
    ServerLaunch launch;
    launch.binary = PITWALL_SERVER_BINARY;
    launch.data_dir = dir_.path();
    launch.args = std::move(args);
    launch.env = std::move(env);
    server_ = std::make_unique<ServerProcess>(launch);
    client_ = makeClient(server_->port());
  }

  void TearDown() override {
    if (HasFailure() && server_) {
      std::cerr << "--- pitwall-server stderr (" << dir_.path() << ") ---\n"
                << server_->stderrText() << "---\n";
    }
  }

  // The server still answers, and its peak resident memory (VmHWM) stayed under `peak_mib`,
  // plus what AddressSanitizer adds (memory_bounds.hpp).
  void expectAliveWithin(double peak_mib) {
    const auto health = client().Get("/healthz");
    EXPECT_TRUE(health && health->status == 200) << describe(health);
    const ProcessMemory m = processMemory(server().pid());
    EXPECT_LT(m.peak_mib, peak_mib + kSanitizerSlackMib) << "VmHWM " << m.peak_mib << " MiB";
  }

  ServerProcess& server() { return *server_; }
  httplib::Client& client() { return *client_; }
  int port() const { return server_->port(); }

  // An LTO job on `track_id` with the default car and `nodes` (small: fast), run to the end.
  json runLto(std::int64_t track_id, int nodes = 300) {
    const json job = submitJob(
        client(), {{"type", "lto"}, {"track_id", track_id}, {"options", {{"nodes", nodes}}}});
    if (!job.is_object()) return job;
    return waitForTerminal(client(), job["id"].get<std::int64_t>());
  }

  TempDir dir_;
  std::unique_ptr<ServerProcess> server_;
  std::unique_ptr<httplib::Client> client_;
};

// A server with FSG uploaded (track_id_) before each test.
class FsgServerTest : public ServerTest {
 protected:
  virtual std::vector<std::string> initialArgs() const { return {}; }
  void SetUp() override {
    start(initialArgs());
    const json track = uploadFsg(client());
    ASSERT_TRUE(track.is_object());
    track_id_ = track["id"].get<std::int64_t>();
  }

  std::int64_t track_id_ = 0;
};

}  // namespace pitwall::testing
