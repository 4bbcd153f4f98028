// Issue 28 #10: the embedded server bounds every request head (line and headers at most 64 KiB,
// sent within --head-timeout of its first byte). Before the change (1f7c970), cpp-httplib 0.11.4
// read any length: 512 MiB in one request line ended the server under a 3 GB cap, 512 MiB of
// headers left it 1.3 GB resident, and a client sending one byte a second held a thread for
// ever.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>

#include "tests/integration/raw_connection.hpp"
#include "tests/integration/server_fixture.hpp"

namespace pitwall::testing {
namespace {

constexpr std::size_t kFlood = std::size_t{512} << 20;

class RequestHeadTest : public ServerTest {
 protected:
  // Sends `prefix`, then `total` bytes of `fill`, then `suffix`, while another thread reads the
  // answer (the server answers long before the flood is sent). The answer's status line.
  std::string flood(const std::string& prefix, char fill, std::size_t total,
                    const std::string& suffix) {
    RawConnection c(port());
    std::string answer;
    std::thread reader([&] { answer = c.readUntilClosed(); });
    c.send(prefix);
    const std::string chunk(1 << 20, fill);
    for (std::size_t sent = 0; sent < total; sent += chunk.size()) {
      if (!c.sendSome(chunk)) break;  // the server has closed
    }
    c.send(suffix);
    c.shutdownWrite();
    reader.join();
    return answer.substr(0, answer.find("\r\n"));
  }
};

TEST_F(RequestHeadTest, AHalfGigabyteRequestLineIs431AndCostsNothing) {
  start();
  EXPECT_EQ(flood("GET /", 'a', kFlood, " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"),
            "HTTP/1.1 431 Request head too large");
  expectAliveWithin(100);
}

TEST_F(RequestHeadTest, HalfAGigabyteOfHeadersIs431) {
  start();
  // One header line after another, 1 KiB each.
  RawConnection c(port());
  std::string answer;
  std::thread reader([&] { answer = c.readUntilClosed(); });
  c.send("GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n");
  std::string lines;
  for (int i = 0; i < 1024; ++i)
    lines += "X-Flood-" + std::to_string(i) + ": " + std::string(1000, 'b') + "\r\n";
  for (std::size_t sent = 0; sent < kFlood; sent += lines.size()) {
    if (!c.sendSome(lines)) break;
  }
  c.shutdownWrite();
  reader.join();
  EXPECT_EQ(answer.rfind("HTTP/1.1 431 Request head too large\r\n", 0), 0u)
      << answer.substr(0, 200);
  EXPECT_NE(answer.find("\"type\":\"/problems/request_head_too_large\""), std::string::npos);
  EXPECT_NE(answer.find("\"max_bytes\":65536"), std::string::npos);
  expectAliveWithin(100);
}

TEST_F(RequestHeadTest, AHeadSentTooSlowlyIs408AtTheDeadline) {
  start({"--head-timeout", "1"});
  RawConnection c(port());
  const auto t0 = std::chrono::steady_clock::now();
  // One byte every 100 ms: each read comes in time, the head does not.
  std::string sent = "GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ";
  for (std::size_t i = 0; i < sent.size() && !c.peerClosed(); ++i) {
    c.send(sent.substr(i, 1));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (int i = 0; i < 50 && !c.peerClosed(); ++i) {
    c.send("x");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(elapsed, 4.5) << "the connection was not ended at the 1 s deadline";
  const auto health = client().Get("/healthz");
  EXPECT_TRUE(health && health->status == 200) << describe(health);
}

TEST_F(RequestHeadTest, TheAnswerToASlowHeadIs408ProblemJson) {
  start({"--head-timeout", "0.5"});
  RawConnection c(port());
  c.send("GET /healthz HTTP/1.1\r\n");
  const std::string answer = c.readUntilClosed();
  EXPECT_EQ(answer.rfind("HTTP/1.1 408 Request head too slow\r\n", 0), 0u) << answer;
  EXPECT_NE(answer.find("application/problem+json"), std::string::npos);
  EXPECT_NE(answer.find("--head-timeout"), std::string::npos);
}

TEST_F(RequestHeadTest, HeadsWithinTheBoundAndLargeBodiesStillWork) {
  start();
  // 60 KiB of headers: under the bound.
  httplib::Headers headers;
  for (int i = 0; i < 60; ++i)
    headers.emplace("X-Big-" + std::to_string(i), std::string(1000, 'h'));
  const auto big = client().Get("/healthz", headers);
  EXPECT_TRUE(big && big->status == 200) << describe(big);
  // The body is not the head: a 15 MB upload is read as before (and refused by its content).
  const auto body =
      client().Post("/v1/tracks?filename=x.csv", std::string(15 << 20, 'z'), "text/csv");
  EXPECT_TRUE(isProblem(body, 422, "track_rejected")) << describe(body);
  // Keep-alive: every request on one connection gets its own bound.
  RawConnection c(port());
  const std::string get = "GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  c.send(get);
  EXPECT_EQ(c.response().first, 200);
  c.send(get);
  EXPECT_EQ(c.response().first, 200);
  c.send("GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nX: " + std::string(70000, 'q') + "\r\n\r\n");
  EXPECT_EQ(c.response().first, 431);
  EXPECT_TRUE(c.closedByServer(5));
}

}  // namespace
}  // namespace pitwall::testing
