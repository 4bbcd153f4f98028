// Issue 14 #4 and #6: what cpp-httplib 0.11.4 cannot defend against (unbounded request and
// header lines, unlimited header count, slowloris) is stopped by the shipped nginx config
// (docker/nginx-pitwall.conf) in front of the real server; the server stays available.
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "tests/integration/nginx_process.hpp"
#include "tests/integration/raw_connection.hpp"
#include "tests/integration/server_fixture.hpp"

#ifndef PITWALL_SOURCE_DIR
#error "PITWALL_SOURCE_DIR must be defined"
#endif

namespace pitwall::testing {
namespace {

class NginxProxyTest : public ServerTest {
 protected:
  void SetUp() override {
    start();
    proxy_ = std::make_unique<NginxProcess>(
        std::string(PITWALL_SOURCE_DIR) + "/docker/nginx-pitwall.conf", port());
    via_ = makeClient(proxy_->port());
  }
  void TearDown() override {
    if (HasFailure() && proxy_) std::cerr << "--- nginx error.log ---\n" << proxy_->errorLog();
    ServerTest::TearDown();
  }

  std::string proxyHost() const { return "127.0.0.1:" + std::to_string(proxy_->port()); }
  // The status of one raw request through the proxy (0: no HTTP answer).
  int rawStatus(const std::string& request) {
    RawConnection c(proxy_->port());
    c.send(request);
    return c.response().first;
  }
  void expectServerAnswers() {
    const auto direct = client().Get("/healthz");
    EXPECT_TRUE(direct && direct->status == 200) << describe(direct);
    const auto proxied = via_->Get("/healthz");
    EXPECT_TRUE(proxied && proxied->status == 200) << describe(proxied);
  }

  std::unique_ptr<NginxProcess> proxy_;
  std::unique_ptr<httplib::Client> via_;
};

TEST_F(NginxProxyTest, ThePageAndTheApiWorkThroughTheProxy) {
  expectServerAnswers();
  // The page served by the proxy posts with its own Origin: the server's check passes it.
  const auto job = via_->Post("/v1/jobs", {{"Origin", "http://" + proxyHost()}},
                              json{{"type", "lto"}, {"track_id", 1}}.dump(), "application/json");
  EXPECT_TRUE(isProblem(job, 422, "unknown_reference"));
  // nginx buffers a chunked upload and passes it on with a Content-Length (the server alone
  // refuses chunked bodies with 411).
  RawConnection c(proxy_->port());
  const std::string csv = readTextFile(std::string(PITWALL_DATA_DIR) +
                                       "/tracks/tumftm_racetrack_database/tracks/Spielberg.csv");
  ASSERT_FALSE(csv.empty());
  char size[32];
  std::snprintf(size, sizeof size, "%zx\r\n", csv.size());
  c.send("POST /v1/tracks?filename=Spielberg.csv HTTP/1.1\r\nHost: " + proxyHost() +
         "\r\nContent-Type: text/csv\r\nTransfer-Encoding: chunked\r\n\r\n" + size + csv +
         "\r\n0\r\n\r\n");
  EXPECT_EQ(c.response().first, 201);
}

TEST_F(NginxProxyTest, HeaderFloodsStopAtTheProxy) {
  const std::string host = "Host: " + proxyHost() + "\r\n";
  // A 1 MiB request line (the server alone buffered 512 MiB of one until it died).
  EXPECT_EQ(
      rawStatus("GET /healthz?" + std::string(1 << 20, 'a') + " HTTP/1.1\r\n" + host + "\r\n"),
      414);
  // One 1 MiB header line.
  EXPECT_EQ(rawStatus("GET /healthz HTTP/1.1\r\n" + host + "X-Big: " + std::string(1 << 20, 'b') +
                      "\r\n\r\n"),
            400);
  // 20 000 small headers (the server alone has no count limit).
  std::string many = "GET /healthz HTTP/1.1\r\n" + host;
  for (int i = 0; i < 20000; ++i) many += "X-" + std::to_string(i) + ": v\r\n";
  EXPECT_EQ(rawStatus(many + "\r\n"), 400);
  // A POST to an unrouted path with neither Content-Length nor Transfer-Encoding: nginx passes
  // it on without a body, and the server answers at once instead of reading until EOF.
  EXPECT_EQ(rawStatus("POST /nowhere HTTP/1.1\r\n" + host + "Connection: close\r\n\r\nGARBAGE"),
            404);
  expectServerAnswers();
}

TEST_F(NginxProxyTest, SlowlorisIsCutOffAndDoesNotPinTheServer) {
  // More slow clients than the server has HTTP threads (64), each trickling one header byte a
  // second: the header deadline (10 s) is not reset by the bytes.
  std::vector<std::unique_ptr<RawConnection>> slow;
  for (int i = 0; i < 80; ++i) {
    slow.push_back(std::make_unique<RawConnection>(proxy_->port()));
    slow.back()->send("GET /healthz HTTP/1.1\r\nHost: " + proxyHost() + "\r\nX-Slow: ");
  }
  const auto start = std::chrono::steady_clock::now();
  std::size_t closed = 0;
  bool checked_service = false;
  while (closed < slow.size() &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(30)) {
    std::this_thread::sleep_for(std::chrono::seconds(1));
    closed = 0;
    for (auto& c : slow) {
      if (c->peerClosed()) {
        ++closed;
      } else {
        c->send("a");
      }
    }
    if (!checked_service) {  // while all 80 are open, the service answers
      expectServerAnswers();
      checked_service = true;
    }
  }
  EXPECT_EQ(closed, slow.size()) << "slow clients still open after 30 s";
  expectServerAnswers();
}

TEST_F(NginxProxyTest, ConnectionsPerClientAreCapped) {
  // 16 uploads whose header has arrived but whose body never comes count against the limit.
  std::vector<std::unique_ptr<RawConnection>> waiting;
  for (int i = 0; i < 16; ++i) {
    waiting.push_back(std::make_unique<RawConnection>(proxy_->port()));
    waiting.back()->send("POST /v1/tracks HTTP/1.1\r\nHost: " + proxyHost() +
                         "\r\nContent-Type: text/csv\r\nContent-Length: 1000\r\n\r\nx");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(rawStatus("GET /healthz HTTP/1.1\r\nHost: " + proxyHost() + "\r\n\r\n"), 429);
  const auto direct = client().Get("/healthz");  // the server itself is untouched
  EXPECT_TRUE(direct && direct->status == 200) << describe(direct);
  waiting.clear();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  expectServerAnswers();
}

TEST_F(NginxProxyTest, EventStreamsPassUnbuffered) {
  const json track = uploadFsg(client());
  ASSERT_TRUE(track.is_object());
  const json job = submitJob(
      client(), {{"type", "lto"}, {"track_id", track["id"]}, {"options", {{"nodes", 1500}}}});
  const std::int64_t id = job["id"].get<std::int64_t>();
  std::string state_at_first_iteration;
  readEvents(
      proxy_->port(), id, std::nullopt,
      [&](const SseEvent& e) {
        if (e.event != "iteration") return true;
        state_at_first_iteration = getJob(client(), id)["state"].get<std::string>();
        return false;
      },
      true);
  // A buffered stream would arrive in one piece at the end, after the job finished.
  EXPECT_EQ(state_at_first_iteration, "running");
}

}  // namespace
}  // namespace pitwall::testing
