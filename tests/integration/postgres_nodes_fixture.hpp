#pragma once

// Several pitwall-server nodes on one throwaway PostgreSQL: the set-up that the node-fault and
// stream-wakeup tests share. A failed test prints every node's stderr.
#include <gtest/gtest.h>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "tests/integration/server_fixture.hpp"
#include "tests/service/postgres_test_server.hpp"

namespace pitwall::testing {

class PostgresNodesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (PostgresTestServer::optedOut()) GTEST_SKIP() << "PITWALL_SKIP_POSTGRES_TESTS=1";
    postgres_ = std::make_unique<PostgresTestServer>();
  }
  void TearDown() override {
    if (!HasFailure()) return;
    for (const auto& node : nodes_) {
      if (node) std::cerr << "--- node stderr ---\n" << node->stderrText() << "---\n";
    }
  }

  // A node with one job worker, on the shared database; `extra` goes after the common flags.
  ServerProcess& startNode(const std::string& role, const std::string& name,
                           const std::vector<std::string>& extra) {
    ServerLaunch launch;
    launch.binary = PITWALL_SERVER_BINARY;
    launch.data_dir = dir_.path();
    launch.args = {"--db", postgres_->url(), "--role", role, "--node-name", name, "--workers", "1"};
    launch.args.insert(launch.args.end(), extra.begin(), extra.end());
    launch.http = role != "worker";
    nodes_.push_back(std::make_unique<ServerProcess>(launch));
    return *nodes_.back();
  }

  TempDir dir_;
  std::unique_ptr<PostgresTestServer> postgres_;
  std::vector<std::unique_ptr<ServerProcess>> nodes_;
};

}  // namespace pitwall::testing
