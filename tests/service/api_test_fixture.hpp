#pragma once

#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/api_types.hpp"
#include "api/problem.hpp"
#include "api/service_context.hpp"
#include "tests/service/temp_dir.hpp"

namespace pitwall::testing {

inline std::string readDataFile(const std::string& relative) {
  std::ifstream in(std::string(PITWALL_DATA_DIR) + "/" + relative, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// A service on a temporary database; handlers are called directly.
class ApiTest : public ::testing::Test {
 protected:
  api::ApiRequest jsonRequest(const nlohmann::json& body) {
    api::ApiRequest r;
    r.method = "POST";
    r.body = body.dump();
    r.headers["content-type"] = "application/json";
    return r;
  }
  // Calls a handler that must throw; returns the problem body it maps to.
  template <typename F>
  nlohmann::json problemOf(F&& call, int expected_status) {
    try {
      call();
    } catch (const api::ApiError& e) {
      EXPECT_EQ(e.status(), expected_status) << e.what();
      return nlohmann::json::parse(api::problemResponse(e, "/test").body);
    }
    ADD_FAILURE() << "no ApiError thrown";
    return {};
  }
  // FSG; `variant` > 0 adds a comment line, so that the bytes, and so the stored track, differ
  // (identical uploads are one track).
  std::int64_t uploadFsg(int variant = 0) {
    api::ApiRequest r;
    r.method = "POST";
    r.body = readDataFile("tracks/amz_fssim/FSG.yaml");
    if (variant > 0) r.body += "\n# copy " + std::to_string(variant) + "\n";
    r.query["filename"] = "FSG.yaml";
    r.query["name"] = "FSG";
    return nlohmann::json::parse(createTrackCall(r).body).at("id").get<std::int64_t>();
  }
  api::ApiResponse createTrackCall(const api::ApiRequest& r);

  TempDir dir_;
  api::ServiceContext ctx_{dir_.file("api.db"), api::ServiceLimits{}};
};

}  // namespace pitwall::testing
