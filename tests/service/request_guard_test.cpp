#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "api/problem.hpp"
#include "api/request_guard.hpp"

namespace pitwall::api {
namespace {

std::string refusal(const std::function<void()>& check) {
  try {
    check();
  } catch (const ApiError& e) {
    return std::to_string(e.status()) + " " + e.type();
  }
  return "ok";
}

TEST(RequestGuard, HostOnALoopbackServer) {
  const OriginPolicy p = makeOriginPolicy("127.0.0.1", {"Pitwall.Example:8080"}, {});
  EXPECT_TRUE(p.loopback_only);
  for (const char* host : {"127.0.0.1:8080", "localhost", "LOCALHOST:1", "[::1]:8080", "127.1.2.3",
                           "pitwall.example", "pitwall.example:99"}) {
    EXPECT_EQ(refusal([&] { checkHost(p, std::string(host)); }), "ok") << host;
  }
  for (const char* host : {"evil.example", "127.0.0.1.evil.example", "localhost.evil:80", ""}) {
    EXPECT_EQ(refusal([&] { checkHost(p, std::string(host)); }), "403 host_not_allowed") << host;
  }
  EXPECT_EQ(refusal([&] { checkHost(p, std::nullopt); }), "ok");
}

TEST(RequestGuard, HostOnAWiderServerOnlyWhenNamed) {
  EXPECT_FALSE(makeOriginPolicy("0.0.0.0", {}, {}).loopback_only);
  EXPECT_EQ(refusal([] { checkHost(makeOriginPolicy("0.0.0.0", {}, {}), "any.example"); }), "ok");
  const OriginPolicy named = makeOriginPolicy("0.0.0.0", {"pitwall.example"}, {});
  EXPECT_EQ(refusal([&] { checkHost(named, "any.example"); }), "403 host_not_allowed");
  EXPECT_EQ(refusal([&] { checkHost(named, "pitwall.example:8080"); }), "ok");
}

TEST(RequestGuard, OriginOfWrites) {
  const OriginPolicy p = makeOriginPolicy("127.0.0.1", {}, {"https://UI.example"});
  const std::string host = "127.0.0.1:8080";
  EXPECT_EQ(refusal([&] { checkOrigin(p, "POST", "http://127.0.0.1:8080", host); }), "ok");
  EXPECT_EQ(refusal([&] { checkOrigin(p, "POST", "https://ui.example", host); }), "ok");
  EXPECT_EQ(refusal([&] { checkOrigin(p, "POST", std::nullopt, host); }), "ok");
  EXPECT_EQ(refusal([&] { checkOrigin(p, "GET", "https://evil.example", host); }), "ok");
  for (const char* origin :
       {"https://evil.example", "null", "http://127.0.0.1:9999", "127.0.0.1:8080"}) {
    EXPECT_EQ(refusal([&] { checkOrigin(p, "POST", std::string(origin), host); }),
              "403 origin_not_allowed")
        << origin;
  }
  EXPECT_EQ(refusal([&] { checkOrigin(p, "POST", "http://127.0.0.1:8080", std::nullopt); }),
            "403 origin_not_allowed");
}

TEST(RequestGuard, JsonContentType) {
  EXPECT_EQ(refusal([] { checkJsonContentType("POST", "/v1/jobs", "application/json"); }), "ok");
  EXPECT_EQ(
      refusal([] { checkJsonContentType("POST", "/v1/jobs", "Application/JSON; charset=utf-8"); }),
      "ok");
  for (const char* type : {"text/plain", "application/jsonx", "multipart/form-data", ""}) {
    EXPECT_EQ(refusal([&] { checkJsonContentType("POST", "/v1/jobs", std::string(type)); }),
              "415 unsupported_media_type")
        << type;
  }
  EXPECT_EQ(refusal([] { checkJsonContentType("POST", "/v1/jobs", std::nullopt); }),
            "415 unsupported_media_type");
}

}  // namespace
}  // namespace pitwall::api
