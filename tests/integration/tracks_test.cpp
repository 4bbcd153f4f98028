// Track and vehicle uploads against the real server.
#include <gtest/gtest.h>

#include "tests/integration/server_fixture.hpp"
#include "tests/integration/track_csv.hpp"

namespace pitwall::testing {
namespace {

class TracksTest : public ServerTest {
 protected:
  void SetUp() override { start(); }
};

void expectFsgFacts(const json& track) {
  ASSERT_TRUE(track.is_object()) << track.dump();
  EXPECT_GT(track["id"].get<std::int64_t>(), 0);
  const json& facts = track["facts"];
  // FSG is a ~300 m autocross circuit built from cones; the car needs about 3 m of width.
  EXPECT_GT(facts["length_m"].get<double>(), 200.0) << facts.dump();
  EXPECT_LT(facts["length_m"].get<double>(), 600.0) << facts.dump();
  EXPECT_GT(facts["points"].get<int>(), 10);
  EXPECT_TRUE(facts["from_cones"].get<bool>());
  EXPECT_GT(facts["min_width_m"].get<double>(), 0.5);
  EXPECT_GE(facts["max_width_m"].get<double>(), facts["min_width_m"].get<double>());
  EXPECT_GT(facts["max_abs_curvature_per_m"].get<double>(), 0.0);
}

TEST_F(TracksTest, MultipartUploadOfFsgReturns201WithFacts) {
  const httplib::MultipartFormDataItems items = {
      {"file", readFsg(), "FSG.yaml", "application/x-yaml"},
      {"name", "FSG multipart", "", ""},
  };
  const auto r = client().Post("/v1/tracks", items);
  ASSERT_TRUE(r && r->status == 201) << describe(r);
  const json track = bodyJson(r);
  expectFsgFacts(track);
  EXPECT_EQ(track["name"], "FSG multipart");
  EXPECT_EQ(track["filename"], "FSG.yaml");
  const std::string self = "/v1/tracks/" + std::to_string(track["id"].get<std::int64_t>());
  EXPECT_EQ(r->get_header_value("Location"), self);

  const auto one = client().Get(self);
  ASSERT_TRUE(one && one->status == 200) << describe(one);
  const json detail = bodyJson(one);
  EXPECT_EQ(detail["facts"], track["facts"]);
  EXPECT_GT(detail["geometry"]["x"].size(), 10u);
  EXPECT_EQ(detail["geometry"]["x"].size(), detail["geometry"]["left_x"].size());

  const json list = listItems(client(), "/v1/tracks");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["id"], track["id"]);
}

TEST_F(TracksTest, RawBodyUploadOfFsgReturns201WithTheSameFacts) {
  const auto r =
      client().Post("/v1/tracks?name=FSG%20raw&filename=FSG.yaml", readFsg(), "application/x-yaml");
  ASSERT_TRUE(r && r->status == 201) << describe(r);
  const json raw = bodyJson(r);
  expectFsgFacts(raw);
  EXPECT_EQ(raw["name"], "FSG raw");

  // The same bytes as multipart are the same track: 200 with the stored one, its name kept
  // (docs/api.md: identical uploads are stored once).
  const httplib::MultipartFormDataItems items = {
      {"file", readFsg(), "FSG.yaml", "application/octet-stream"}, {"name", "FSG", "", ""}};
  const auto again = client().Post("/v1/tracks", items);
  ASSERT_TRUE(again && again->status == 200) << describe(again);
  const json multipart = bodyJson(again);
  EXPECT_EQ(multipart["facts"], raw["facts"]);
  EXPECT_EQ(multipart["source_sha256"], raw["source_sha256"]);
  EXPECT_EQ(multipart["id"], raw["id"]);
  EXPECT_EQ(multipart["name"], "FSG raw");
  EXPECT_EQ(listItems(client(), "/v1/tracks").size(), 1u);
}

TEST_F(TracksTest, RawCsvBodyWithoutFilenameIsReadAsCsv) {
  const auto r = client().Post("/v1/tracks?name=circle", circleCsv(), "text/csv");
  ASSERT_TRUE(r && r->status == 201) << describe(r);
  const json track = bodyJson(r);
  EXPECT_EQ(track["name"], "circle");
  EXPECT_NEAR(track["facts"]["length_m"].get<double>(), 2 * kPi * 30, 2.0) << track.dump();
}

TEST_F(TracksTest, TheDefaultCarExistsAndAVehicleUploadIsStored) {
  const json before = listItems(client(), "/v1/vehicles");
  ASSERT_EQ(before.size(), 1u);
  EXPECT_TRUE(before[0]["is_default"].get<bool>());
  EXPECT_EQ(before[0]["id"], 1);

  const auto r = client().Post("/v1/vehicles", json{{"name", "heavy"}, {"mass_kg", 250}}.dump(),
                               "application/json");
  ASSERT_TRUE(r && r->status == 201) << describe(r);
  const json vehicle = bodyJson(r);
  EXPECT_EQ(vehicle["name"], "heavy");
  EXPECT_EQ(vehicle["params"]["mass_kg"], 250);
  EXPECT_FALSE(vehicle["is_default"].get<bool>());
  const auto one = client().Get("/v1/vehicles/" + std::to_string(vehicle["id"].get<int>()));
  ASSERT_TRUE(one && one->status == 200) << describe(one);
  EXPECT_EQ(bodyJson(one)["params"], vehicle["params"]);
  EXPECT_EQ(listItems(client(), "/v1/vehicles").size(), 2u);
}

}  // namespace
}  // namespace pitwall::testing
