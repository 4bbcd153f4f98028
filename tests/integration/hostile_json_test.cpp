// Issue 14 #1: JSON nested deeper than the bound is refused with its line and column before any
// recursive use of the value (copy, dump), on every route that reads JSON, and the server lives.
#include <gtest/gtest.h>

#include <string>

#include "tests/integration/server_fixture.hpp"

namespace pitwall::testing {
namespace {

// {"<key>":[[[[…]]]]} with `depth` brackets: about 2 bytes per level.
std::string deepArrayMember(const std::string& key, std::size_t depth) {
  return "{\"" + key + "\":" + std::string(depth, '[') + std::string(depth, ']') + "}";
}

class HostileJsonTest : public ServerTest {
 protected:
  void SetUp() override { start(); }

  // The problem of a rejected body, after checking status and type; and the server still
  // answers afterwards (a stack overflow would have killed it).
  json rejected(const httplib::Result& r, int status, const std::string& type) {
    EXPECT_TRUE(isProblem(r, status, type));
    const auto health = client().Get("/healthz");
    EXPECT_TRUE(health && health->status == 200) << describe(health);
    return r ? json::parse(r->body, nullptr, false) : json();
  }
};

TEST_F(HostileJsonTest, DeeplyNestedJobBodyIs400WithWhere) {
  const std::string body = deepArrayMember("type", 100000);  // 200 KB, the finding's body
  const json p =
      rejected(client().Post("/v1/jobs", body, "application/json"), 400, "json_too_deep");
  EXPECT_EQ(p["line"], 1);
  EXPECT_EQ(p["column"], 8 + 64);  // {"type": then the 64th [ opens level 65
  EXPECT_EQ(p["max_depth"], 64);
  EXPECT_NE(p["detail"].get<std::string>().find("deeper than 64"), std::string::npos) << p;
}

TEST_F(HostileJsonTest, NestingAtTheBoundIsOrdinaryValidation) {
  // 64 levels in all (the object plus 63 arrays) is allowed: the usual field error follows.
  const json p =
      rejected(client().Post("/v1/jobs", deepArrayMember("type", 63), "application/json"), 400,
               "invalid_field");
  EXPECT_EQ(p["field"], "type");
}

TEST_F(HostileJsonTest, BracketsInsideStringsDoNotCount) {
  const std::string body = "{\"type\":\"" + std::string(1000, '[') + "\"}";
  const json p =
      rejected(client().Post("/v1/jobs", body, "application/json"), 400, "invalid_field");
  EXPECT_EQ(p["field"], "type");
}

TEST_F(HostileJsonTest, DeeplyNestedVehicleAndRegressRunAre400) {
  rejected(client().Post("/v1/vehicles", deepArrayMember("mass_kg", 100000), "application/json"),
           400, "json_too_deep");
  const std::string run = "{\"suite\":\"s\",\"passed\":true,\"results\":[" +
                          std::string(50000, '{') + std::string(50000, '}') + "]}";
  rejected(client().Post("/v1/regress-runs", run, "application/json"), 400, "json_too_deep");
}

TEST_F(HostileJsonTest, DeeplyNestedTrackJsonIsRejectedWithItsLine) {
  const std::string track =
      "{\"x\":[1,2,3],\n\"y\":" + std::string(100000, '[') + std::string(100000, ']') + "}";
  const json p = rejected(client().Post("/v1/tracks?filename=t.json", track, "application/json"),
                          422, "track_rejected");
  EXPECT_EQ(p["code"], "parse_error");
  EXPECT_EQ(p["line"], 2);
  EXPECT_NE(p["detail"].get<std::string>().find("deeper than 64"), std::string::npos) << p;
  // The MPCC flavour of the JSON track goes through the same parser.
  const std::string mpcc = "{\"X_i\":" + std::string(100000, '[') + std::string(100000, ']') + "}";
  rejected(client().Post("/v1/tracks?filename=m.json", mpcc, "application/json"), 422,
           "track_rejected");
}

TEST_F(HostileJsonTest, NumbersBeyondDoubleAre400Not500) {
  // Found by fuzzing the vehicle reader: 1e400 escaped as a 500.
  const json p = rejected(client().Post("/v1/jobs", "{\"type\":\n 1e400}", "application/json"), 400,
                          "malformed_json");
  EXPECT_EQ(p["line"], 2);
  rejected(client().Post("/v1/vehicles", "{\"mass_kg\": -3e999}", "application/json"), 400,
           "malformed_json");
  const json t =
      rejected(client().Post("/v1/tracks?filename=t.json", "{\"x\":[1e400]}", "application/json"),
               422, "track_rejected");
  EXPECT_EQ(t["code"], "parse_error");
}

}  // namespace
}  // namespace pitwall::testing
