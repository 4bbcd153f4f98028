#include <set>

#include "api/job_handlers.hpp"
#include "api/json_body.hpp"
#include "api/routes.hpp"
#include "api/track_handlers.hpp"
#include "api/vehicle_handlers.hpp"
#include "tests/service/api_test_fixture.hpp"

namespace pitwall::testing {

api::ApiResponse ApiTest::createTrackCall(const api::ApiRequest& r) {
  return api::createTrack(ctx_, r);
}

namespace {

using nlohmann::json;

int trackCount(api::ServiceContext& ctx) {
  api::ApiRequest list;
  return static_cast<int>(json::parse(api::listTracks(ctx, list).body).at("items").size());
}

TEST_F(ApiTest, TrackUploadReturnsFactsAndLocation) {
  api::ApiRequest r;
  r.form["file"] = {"FSG.yaml", readDataFile("tracks/amz_fssim/FSG.yaml")};
  const api::ApiResponse response = api::createTrack(ctx_, r);
  EXPECT_EQ(response.status, 201);
  const json body = json::parse(response.body);
  EXPECT_EQ(body.at("name"), "FSG");
  EXPECT_EQ(body.at("format"), "fssim_yaml");
  EXPECT_NEAR(body.at("facts").at("length_m").get<double>(), 307.6, 1.0);
  EXPECT_EQ(response.headers.at(0).second,
            "/v1/tracks/" + std::to_string(body.at("id").get<int>()));

  api::ApiRequest get;
  get.path_params["id"] = std::to_string(body.at("id").get<int>());
  const json one = json::parse(api::getTrack(ctx_, get).body);
  EXPECT_GT(one.at("geometry").at("x").size(), 100u);
  EXPECT_EQ(one.at("geometry").at("x").size(), one.at("geometry").at("left_y").size());
}

TEST_F(ApiTest, RejectedTrackNamesCodeAndLineAndStoresNothing) {
  api::ApiRequest r;
  r.query["filename"] = "bad.csv";
  r.body = "# x_m,y_m,w_tr_right_m,w_tr_left_m\n";
  for (int i = 0; i < 40; ++i) {
    const double t = 2 * M_PI * i / 40.0;
    r.body += (i == 2 ? std::string("nan") : std::to_string(20 * std::cos(t))) + "," +
              std::to_string(20 * std::sin(t)) + ",1.5,1.5\n";
  }
  const json p = problemOf([&] { api::createTrack(ctx_, r); }, 422);
  EXPECT_EQ(p.at("type"), "/problems/track_rejected");
  EXPECT_TRUE(p.contains("code"));
  EXPECT_EQ(p.at("line"), 4) << p.dump();
  EXPECT_EQ(trackCount(ctx_), 0);
}

TEST_F(ApiTest, SelfCrossingTrackIsRejected) {
  // A figure eight: the centre line crosses itself.
  std::string csv = "# x_m,y_m,w_tr_right_m,w_tr_left_m\n";
  for (int i = 0; i < 200; ++i) {
    const double t = 2 * M_PI * i / 200.0;
    csv += std::to_string(40 * std::sin(t)) + "," + std::to_string(20 * std::sin(2 * t)) +
           ",1.5,1.5\n";
  }
  api::ApiRequest r;
  r.query["filename"] = "eight.csv";
  r.body = csv;
  const json p = problemOf([&] { api::createTrack(ctx_, r); }, 422);
  EXPECT_EQ(p.at("type"), "/problems/track_rejected");
  EXPECT_EQ(trackCount(ctx_), 0);
}

TEST_F(ApiTest, EmptyUploadAndBadNames) {
  api::ApiRequest r;
  r.query["filename"] = "x.csv";
  EXPECT_EQ(problemOf([&] { api::createTrack(ctx_, r); }, 400).at("type"),
            "/problems/empty_upload");
  r.body = "1,2,3,4\n";
  r.query["name"] = std::string("bad\x01name");
  EXPECT_EQ(problemOf([&] { api::createTrack(ctx_, r); }, 400).at("field"), "name");
  api::ApiRequest form;
  form.form["upload"] = {"x.csv", "1,2"};
  EXPECT_EQ(problemOf([&] { api::createTrack(ctx_, form); }, 400).at("field"), "file");
}

TEST_F(ApiTest, VehicleValidationNamesTheKey) {
  EXPECT_EQ(problemOf(
                [&] {
                  api::createVehicle(ctx_, jsonRequest({{"mass_kg", -3.0}}));
                },
                422)
                .at("field"),
            "mass_kg");
  EXPECT_EQ(problemOf(
                [&] {
                  api::createVehicle(ctx_, jsonRequest({{"mass_kgg", 200.0}}));
                },
                422)
                .at("field"),
            "mass_kgg");
  api::ApiRequest malformed;
  malformed.body = "{\n  \"mass_kg\": 190,\n  oops\n}";
  const json p = problemOf([&] { api::createVehicle(ctx_, malformed); }, 400);
  EXPECT_EQ(p.at("type"), "/problems/malformed_json");
  EXPECT_EQ(p.at("line"), 3);
  api::ApiRequest list;
  EXPECT_EQ(json::parse(api::listVehicles(ctx_, list).body).at("items").size(), 1u);  // default
}

TEST_F(ApiTest, VehicleUploadKeepsEveryKey) {
  const api::ApiResponse r =
      api::createVehicle(ctx_, jsonRequest({{"name", "heavy"}, {"mass_kg", 250.0}}));
  EXPECT_EQ(r.status, 201);
  const json v = json::parse(r.body);
  EXPECT_EQ(v.at("params").at("mass_kg"), 250.0);
  EXPECT_TRUE(v.at("params").contains("yaw_inertia_kgm2"));
  EXPECT_FALSE(v.at("is_default").get<bool>());
}

TEST(FieldReader, IntegersRangesAndUnknownKeys) {
  const json doc = {{"a", 3.0}, {"b", 3.5}, {"c", "x"}, {"d", 1e300}};
  api::FieldReader in(doc, "options");
  EXPECT_EQ(in.integer("a", 0, 10), 3);
  EXPECT_THROW(in.integer("b", 0, 10), api::ApiError);
  EXPECT_THROW(in.number("c", 0, 1), api::ApiError);
  EXPECT_THROW(in.number("d", 0, 1e6), api::ApiError);
  EXPECT_FALSE(in.integer("missing", 0, 1));
  const json typo = {{"nodes", 10}, {"node", 10}};
  api::FieldReader t(typo, "options");
  t.integer("nodes", 0, 100);
  try {
    t.rejectUnknown();
    FAIL();
  } catch (const api::ApiError& e) {
    EXPECT_EQ(e.extra().at("field"), "options.node");
  }
}

TEST(Problem, ShapeFollowsRfc9457) {
  const api::ApiResponse r = api::problemResponse(
      api::invalidField("options.nodes", "must be between 0 and 20000"), "/v1/jobs");
  EXPECT_EQ(r.content_type, "application/problem+json");
  const json p = json::parse(r.body);
  for (const char* key : {"type", "title", "status", "detail", "instance", "field"}) {
    EXPECT_TRUE(p.contains(key)) << key;
  }
  EXPECT_EQ(p.at("status"), 400);
}

TEST_F(ApiTest, OpenApiDocumentsEveryRoute) {
  const json doc = json::parse(api::openapi(ctx_, {}).body);
  for (const api::Route& r : api::apiRoutes()) {
    std::string method = r.method;
    for (char& c : method) c = static_cast<char>(std::tolower(c));
    EXPECT_TRUE(doc.at("paths").contains(r.openapi_path)) << r.openapi_path;
    EXPECT_TRUE(doc.at("paths").at(r.openapi_path).contains(method)) << r.openapi_path;
  }
}

}  // namespace
}  // namespace pitwall::testing
