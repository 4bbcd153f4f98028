// Issue 14 #5, #7, #10, #11 (ids): what the server refuses before reading a body, and how.
#include <gtest/gtest.h>

#include <string>

#include "tests/integration/raw_connection.hpp"
#include "tests/integration/server_fixture.hpp"

namespace pitwall::testing {
namespace {

class RequestGuardTest : public ServerTest {
 protected:
  void SetUp() override { start(); }

  std::string self() const { return "127.0.0.1:" + std::to_string(port()); }

  // Sends a request that is refused before its body is read, waits for the answer, then sends
  // a complete GET as if it were the body. The refusal must say Connection: close and the GET
  // must never be answered on this connection.
  void expectClosedAfterRefusal(const std::string& head, int status) {
    RawConnection c(port());
    c.send(head);
    c.response();
    const std::string answer = c.lastHead() + "\r\n";
    EXPECT_EQ(answer.rfind("HTTP/1.1 " + std::to_string(status), 0), 0u) << answer;
    EXPECT_NE(answer.find("\r\nConnection: close\r\n"), std::string::npos) << answer;
    c.send("GET /healthz HTTP/1.1\r\nHost: " + self() + "\r\n\r\n");
    const std::string rest = c.readUntilClosed();
    EXPECT_EQ(rest.find("HTTP/1.1 200"), std::string::npos) << "smuggled request answered:\n"
                                                            << rest;
  }
};

TEST_F(RequestGuardTest, RangesAreIgnoredNotMultiplied) {
  const auto whole = client().Get("/openapi.json");
  ASSERT_TRUE(whole && whole->status == 200) << describe(whole);
  std::string ranges = "bytes=0-0";
  for (int i = 1; i < 1900; ++i) ranges += ",0-" + std::to_string(i % 10);  // 7.6 KB
  const auto r = client().Get("/openapi.json", {{"Range", ranges}});
  ASSERT_TRUE(r) << describe(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->body.size(), whole->body.size());
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  // One range is ignored too: 0.11.4 cut it out of any response (errors included) under 200.
  const auto one = client().Get("/v1/jobs/999", {{"Range", "bytes=0-9"}});
  EXPECT_TRUE(isProblem(one, 404, "not_found"));
  ASSERT_TRUE(one) << describe(one);
  EXPECT_TRUE(one->get_header_value("Content-Range").empty());
}

TEST_F(RequestGuardTest, ForeignHostIsRefusedLoopbackNamesAreNot) {
  // DNS rebinding: a page of evil.example whose name now resolves to 127.0.0.1.
  const auto evil = client().Get("/v1/jobs", {{"Host", "evil.example:" + std::to_string(port())}});
  EXPECT_TRUE(isProblem(evil, 403, "host_not_allowed"));
  for (const std::string& host :
       {"localhost:" + std::to_string(port()), self(), std::string("[::1]")}) {
    const auto ok = client().Get("/v1/jobs", {{"Host", host}});
    EXPECT_TRUE(ok && ok->status == 200) << host << ": " << describe(ok);
  }
}

TEST_F(RequestGuardTest, AllowedHostsAndOriginsAreConfigurable) {
  start({"--allowed-hosts", "pitwall.example", "--allowed-origins", "https://ui.example"});
  const auto named = client().Get("/v1/jobs", {{"Host", "pitwall.example"}});
  EXPECT_TRUE(named && named->status == 200) << describe(named);
  const auto post = client().Post("/v1/jobs", {{"Origin", "https://ui.example"}},
                                  json{{"type", "lto"}}.dump(), "application/json");
  EXPECT_TRUE(isProblem(post, 400, "invalid_field"));  // past the guard, to validation
}

TEST_F(RequestGuardTest, CrossSiteWritesAreRefusedSameOriginAndCliAreNot) {
  const json job = {{"type", "lto"}, {"track_id", 1}};
  const auto evil = client().Post("/v1/jobs", {{"Origin", "https://evil.example"}}, job.dump(),
                                  "application/json");
  EXPECT_TRUE(isProblem(evil, 403, "origin_not_allowed"));
  const auto sandboxed =
      client().Post("/v1/jobs", {{"Origin", "null"}}, job.dump(), "application/json");
  EXPECT_TRUE(isProblem(sandboxed, 403, "origin_not_allowed"));
  // A cross-site multipart form upload (a "simple" request, no preflight) is refused too.
  httplib::MultipartFormDataItems form = {{"file", "x,y\n", "t.csv", "text/csv"}};
  const auto upload = client().Post("/v1/tracks", {{"Origin", "https://evil.example"}}, form);
  EXPECT_TRUE(isProblem(upload, 403, "origin_not_allowed"));
  const auto cancel =
      client().Post("/v1/jobs/1/cancel", {{"Origin", "https://evil.example"}}, "", "");
  EXPECT_TRUE(isProblem(cancel, 403, "origin_not_allowed"));
  // The web page this server serves, and clients that send no Origin, pass to validation
  // (422: there is no track 1).
  const auto page =
      client().Post("/v1/jobs", {{"Origin", "http://" + self()}}, job.dump(), "application/json");
  EXPECT_TRUE(isProblem(page, 422, "unknown_reference"));
  EXPECT_TRUE(isProblem(postJob(client(), job), 422, "unknown_reference"));
  // Reads from another origin are not writes (the browser's CORS rules keep their answers).
  const auto read = client().Get("/v1/jobs", {{"Origin", "https://evil.example"}});
  EXPECT_TRUE(read && read->status == 200) << describe(read);
  EXPECT_TRUE(listItems(client(), "/v1/jobs").empty());
}

TEST_F(RequestGuardTest, JsonRoutesTakeOnlyApplicationJson) {
  const std::string job = json{{"type", "lto"}, {"track_id", 1}}.dump();
  for (const char* type : {"text/plain", "multipart/form-data; boundary=x", ""}) {
    const auto r = client().Post("/v1/jobs", job, type);
    EXPECT_TRUE(isProblem(r, 415, "unsupported_media_type")) << type;
  }
  const auto vehicle = client().Post("/v1/vehicles", "{\"name\":\"x\"}", "text/plain");
  const json p = bodyJson(vehicle);
  EXPECT_TRUE(isProblem(vehicle, 415, "unsupported_media_type"));
  EXPECT_EQ(p.value("header", ""), "Content-Type");
  EXPECT_NE(p.value("detail", "").find("POST /v1/vehicles takes a JSON body"), std::string::npos)
      << p;
  const auto deploy = client().Post("/v1/tracks/1/deployment", "{\"job_id\":1}", "text/plain");
  EXPECT_TRUE(isProblem(deploy, 415, "unsupported_media_type"));
  const auto charset = client().Post("/v1/jobs", job, "application/json; charset=utf-8");
  EXPECT_TRUE(isProblem(charset, 422, "unknown_reference"));
  EXPECT_TRUE(listItems(client(), "/v1/jobs").empty());
}

TEST_F(RequestGuardTest, EarlyRefusalsCloseTheConnection) {
  const std::string host = "Host: " + self() + "\r\n";
  expectClosedAfterRefusal("POST /v1/tracks HTTP/1.1\r\n" + host +
                               "Content-Type: text/csv\r\nContent-Encoding: gzip\r\n"
                               "Content-Length: 42\r\n\r\n",
                           415);
  expectClosedAfterRefusal("POST /v1/jobs HTTP/1.1\r\n" + host +
                               "Content-Type: text/plain\r\nContent-Length: 42\r\n\r\n",
                           415);
  expectClosedAfterRefusal(
      "POST /v1/tracks HTTP/1.1\r\n" + host + "Transfer-Encoding: chunked\r\n\r\n", 411);
  expectClosedAfterRefusal("POST /v1/tracks HTTP/1.1\r\n" + host +
                               "Content-Type: text/csv\r\nContent-Length: 999999999\r\n\r\n",
                           413);
  start({}, {{"PITWALL_TOKENS", "s3cret"}});
  expectClosedAfterRefusal("POST /v1/jobs HTTP/1.1\r\n" + host +
                               "Content-Type: application/json\r\nContent-Length: 42\r\n\r\n",
                           401);
}

TEST_F(RequestGuardTest, BodylessPostToNoRouteIsAnsweredAtOnce) {
  // Issue 14 #4 (third part): 0.11.4 read such a request's connection until EOF.
  RawConnection c(port());
  c.send("POST /nowhere HTTP/1.1\r\nHost: " + self() + "\r\n\r\n");
  EXPECT_EQ(c.response().first, 404);
  EXPECT_NE(c.lastHead().find("Connection: close"), std::string::npos) << c.lastHead();
}

TEST_F(RequestGuardTest, HugeIdsAreNotFoundNot500) {
  for (const char* path :
       {"/v1/jobs/99999999999999999999/events", "/v1/jobs/99999999999999999999",
        "/v1/tracks/99999999999999999999", "/v1/jobs/99999999999999999999/raceline"}) {
    EXPECT_TRUE(isProblem(client().Get(path), 404, "not_found")) << path;
  }
}

}  // namespace
}  // namespace pitwall::testing
