// Every bad input gets its 4xx with an application/problem+json body naming the field or line,
// and nothing is half-written: the lists are unchanged afterwards.
#include <gtest/gtest.h>

#include <sstream>

#include "tests/integration/raw_connection.hpp"
#include "tests/integration/server_fixture.hpp"
#include "tests/integration/track_csv.hpp"

namespace pitwall::testing {
namespace {

class BadInputTest : public FsgServerTest {
 protected:
  std::vector<std::string> initialArgs() const override { return {"--max-body-mb", "1"}; }

  // The problem body of a rejected request, after checking status and type.
  json rejected(const httplib::Result& r, int status, const std::string& type) {
    EXPECT_TRUE(isProblem(r, status, type));
    return r ? json::parse(r->body, nullptr, false) : json();
  }

  void expectNothingNew() {
    EXPECT_EQ(listItems(client(), "/v1/tracks").size(), 1u);
    EXPECT_EQ(listItems(client(), "/v1/vehicles").size(), 1u);
    EXPECT_EQ(listItems(client(), "/v1/jobs").size(), 0u);
  }

  httplib::Result postTrackCsv(const std::string& csv) {
    return client().Post("/v1/tracks?name=bad&filename=bad.csv", csv, "text/csv");
  }

  json ltoBody() const {
    return {{"type", "lto"}, {"track_id", track_id_}, {"options", {{"nodes", 300}}}};
  }
};

TEST_F(BadInputTest, MalformedJsonNamesLineAndColumn) {
  const std::string body = "{\n  \"type\": \"lto\",\n  \"track_id\": 1,,\n}";
  const json p =
      rejected(client().Post("/v1/jobs", body, "application/json"), 400, "malformed_json");
  EXPECT_EQ(p["line"], 3) << p.dump();
  EXPECT_EQ(p["column"], 17) << p.dump();
  EXPECT_NE(p["detail"].get<std::string>().find("line 3"), std::string::npos) << p.dump();
  EXPECT_EQ(p["instance"], "/v1/jobs");
  const json v = rejected(client().Post("/v1/vehicles", "{\"mass_kg\": }", "application/json"), 400,
                          "malformed_json");
  EXPECT_EQ(v["line"], 1);
  EXPECT_TRUE(
      isProblem(client().Post("/v1/jobs", "[1, 2]", "application/json"), 400, "invalid_field"));
  expectNothingNew();
}

TEST_F(BadInputTest, WrongTypesNameTheField) {
  json body = ltoBody();
  body["track_id"] = "1";
  EXPECT_EQ(rejected(postJob(client(), body), 400, "invalid_field")["field"], "track_id");
  body = ltoBody();
  body["type"] = 5;
  EXPECT_EQ(rejected(postJob(client(), body), 400, "invalid_field")["field"], "type");
  body = ltoBody();
  body["type"] = "race";
  EXPECT_EQ(rejected(postJob(client(), body), 400, "invalid_field")["field"], "type");
  body = ltoBody();
  body["options"]["nodes"] = "many";
  EXPECT_EQ(rejected(postJob(client(), body), 400, "invalid_field")["field"], "options.nodes");
  body = ltoBody();
  body["options"]["nodes"] = 1e9;
  EXPECT_EQ(rejected(postJob(client(), body), 400, "invalid_field")["field"], "options.nodes");
  body = ltoBody();
  body["options"] = "fast";
  EXPECT_EQ(rejected(postJob(client(), body), 400, "invalid_field")["field"], "options");
  body = ltoBody();
  body.erase("track_id");
  EXPECT_EQ(rejected(postJob(client(), body), 400, "invalid_field")["field"], "track_id");
  expectNothingNew();
}

TEST_F(BadInputTest, UnknownFieldsAreRejectedWithTheirPath) {
  json body = ltoBody();
  body["options"]["node"] = 300;
  const json p = rejected(postJob(client(), body), 400, "invalid_field");
  EXPECT_EQ(p["field"], "options.node") << p.dump();
  EXPECT_NE(p["detail"].get<std::string>().find("nodes"), std::string::npos) << p.dump();
  body = ltoBody();
  body["colour"] = "red";
  EXPECT_EQ(rejected(postJob(client(), body), 400, "invalid_field")["field"], "colour");
  expectNothingNew();
}

TEST_F(BadInputTest, UnknownIdsAre422NamingTheField) {
  json body = ltoBody();
  body["track_id"] = 999;
  EXPECT_EQ(rejected(postJob(client(), body), 422, "unknown_reference")["field"], "track_id");
  body = ltoBody();
  body["vehicle_id"] = 999;
  EXPECT_EQ(rejected(postJob(client(), body), 422, "unknown_reference")["field"], "vehicle_id");
  EXPECT_EQ(rejected(postJob(client(), {{"type", "sim"}, {"lto_job_id", 999}}), 422,
                     "unknown_reference")["field"],
            "lto_job_id");
  EXPECT_TRUE(isProblem(client().Get("/v1/tracks/999"), 404, "not_found"));
  EXPECT_TRUE(isProblem(client().Get("/v1/vehicles/999"), 404, "not_found"));
  EXPECT_TRUE(isProblem(client().Get("/v1/jobs/999"), 404, "not_found"));
  expectNothingNew();
}

TEST_F(BadInputTest, NanInATrackCsvNamesTheLine) {
  // Point 6 is on line 8 (one header line, lines count from 1).
  const json p = rejected(postTrackCsv(circleCsv(6)), 422, "track_rejected");
  EXPECT_EQ(p["code"], "not_finite") << p.dump();
  EXPECT_EQ(p["line"], 8) << p.dump();
  EXPECT_NE(p["detail"].get<std::string>().find("line 8"), std::string::npos) << p.dump();
  expectNothingNew();
}

TEST_F(BadInputTest, SelfCrossingTrackIsRejectedWithItsCode) {
  const json p = rejected(postTrackCsv(figureEightCsv()), 422, "track_rejected");
  EXPECT_EQ(p["code"], "self_intersecting") << p.dump();
  EXPECT_TRUE(p.contains("line")) << p.dump();
  expectNothingNew();
}

TEST_F(BadInputTest, NonClosedTrackIsRejectedWithItsCode) {
  const json p = rejected(postTrackCsv(openArcCsv()), 422, "track_rejected");
  EXPECT_EQ(p["code"], "not_closed") << p.dump();
  EXPECT_EQ(p["line"], 41) << p.dump();  // the last point
  expectNothingNew();
}

TEST_F(BadInputTest, UnparseableAndEmptyUploads) {
  const json p =
      rejected(client().Post("/v1/tracks?filename=x.csv", "x,y\n1,2\nnot,a,number\n", "text/csv"),
               422, "track_rejected");
  EXPECT_TRUE(p.contains("code")) << p.dump();
  EXPECT_TRUE(
      isProblem(client().Post("/v1/tracks?filename=x.csv", "", "text/csv"), 400, "empty_upload"));
  const httplib::MultipartFormDataItems wrong_part = {{"track", circleCsv(), "c.csv", "text/csv"}};
  EXPECT_EQ(rejected(client().Post("/v1/tracks", wrong_part), 400, "invalid_field")["field"],
            "file");
  expectNothingNew();
}

TEST_F(BadInputTest, UploadOverMaxBodyIs413BeforeTheBodyIsRead) {
  RawConnection c(port());
  const std::size_t announced = 2u << 20;  // 2 MiB against --max-body-mb 1
  c.send(
      "POST /v1/tracks?filename=big.csv HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: "
      "text/csv\r\nContent-Length: " +
      std::to_string(announced) + "\r\n\r\n");
  c.send(std::string(64 * 1024, '1'));
  const auto [status, body] = c.response();
  EXPECT_EQ(status, 413) << body;
  const json p = json::parse(body, nullptr, false);
  EXPECT_EQ(p.value("type", ""), "/problems/payload_too_large") << body;
  expectNothingNew();
}

TEST_F(BadInputTest, ChunkedBodyIs411) {
  // Refused before any byte of the body is read, since its size is unknown (CVE-2025-46728).
  RawConnection c(port());
  const std::string csv = circleCsv();
  std::ostringstream chunk;
  chunk << std::hex << csv.size() << "\r\n" << csv << "\r\n";
  c.send(
      "POST /v1/tracks?filename=c.csv HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: "
      "text/csv\r\nTransfer-Encoding: chunked\r\n\r\n" +
      chunk.str());
  const auto [status, body] = c.response();
  EXPECT_EQ(status, 411) << body;
  const json p = json::parse(body, nullptr, false);
  EXPECT_EQ(p.value("type", ""), "/problems/length_required") << body;
  expectNothingNew();
}

TEST_F(BadInputTest, PostWithoutContentLengthIsRoutedNotABare400) {
  // `curl -X POST .../cancel` sends no Content-Length; cpp-httplib alone would answer 400.
  RawConnection c(port());
  c.send("POST /v1/jobs/999/cancel HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
  const auto [status, body] = c.response();
  EXPECT_EQ(status, 404) << body;
  EXPECT_EQ(json::parse(body, nullptr, false).value("type", ""), "/problems/not_found") << body;
}

TEST_F(BadInputTest, CompressedBodyIs415) {
  auto c = makeClient(port());
  c->set_compress(true);  // gzip, Content-Encoding: gzip
  const auto r = c->Post("/v1/tracks?filename=c.csv", circleCsv(), "text/csv");
  EXPECT_TRUE(isProblem(r, 415, "unsupported_encoding")) << describe(r);
  // Even when the body is not actually compressed: the header alone decides.
  const auto plain = client().Post("/v1/tracks?filename=c.csv", {{"Content-Encoding", "br"}},
                                   circleCsv(), "text/csv");
  EXPECT_TRUE(isProblem(plain, 415, "unsupported_encoding")) << describe(plain);
  expectNothingNew();
}

TEST_F(BadInputTest, FormUrlencodedBodyIs415) {
  const auto r = client().Post("/v1/tracks", circleCsv(), "application/x-www-form-urlencoded");
  EXPECT_TRUE(isProblem(r, 415, "unsupported_media_type")) << describe(r);
  const auto params = client().Post("/v1/jobs", httplib::Params{{"type", "lto"}});
  EXPECT_TRUE(isProblem(params, 415, "unsupported_media_type")) << describe(params);
  expectNothingNew();
}

TEST_F(BadInputTest, BadVehicleIs422NamingTheField) {
  const auto post = [this](const json& v) {
    return client().Post("/v1/vehicles", v.dump(), "application/json");
  };
  EXPECT_EQ(rejected(post({{"name", "x"}, {"mass_kg", -1}}), 422, "vehicle_rejected")["field"],
            "mass_kg");
  EXPECT_EQ(rejected(post({{"name", "x"}, {"mass_kg", "heavy"}}), 422, "vehicle_rejected")["field"],
            "mass_kg");
  EXPECT_EQ(rejected(post({{"name", "x"}, {"mass", 200}}), 422, "vehicle_rejected")["field"],
            "mass");
  expectNothingNew();
}

// Node 18's fetch ends a multipart body right after the closing boundary, without the CRLF that
// cpp-httplib insists on: the library refuses it before any route runs. The answer names what the
// parser wants; the same body with the CRLF is read (and here rejected for its content, 422).
TEST_F(BadInputTest, UnreadableMultipartSaysWhatTheParserWants) {
  const std::string boundary = "----node18-style";
  const std::string body = "--" + boundary +
                           "\r\nContent-Disposition: form-data; name=\"file\"; "
                           "filename=\"broken.csv\"\r\nContent-Type: text/csv\r\n\r\n"
                           "garbage,\n1,2\n\r\n--" +
                           boundary + "--";
  const std::string type = "multipart/form-data; boundary=" + boundary;
  const json p = rejected(client().Post("/v1/tracks", body, type), 400, "unreadable_multipart");
  EXPECT_NE(p["detail"].get<std::string>().find("closing boundary"), std::string::npos) << p;
  EXPECT_EQ(p["instance"], "/v1/tracks");
  EXPECT_TRUE(isProblem(client().Post("/v1/tracks", body + "\r\n", type), 422, "track_rejected"));
  expectNothingNew();
}

}  // namespace
}  // namespace pitwall::testing
