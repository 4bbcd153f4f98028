// POST /v1/logs and the identify job's request checks, by calling the handlers.
#include <string>

#include "api/job_handlers.hpp"
#include "api/log_handlers.hpp"
#include "tests/service/api_test_fixture.hpp"

namespace pitwall::testing {
namespace {

using nlohmann::json;

const std::string kHeader = "time_s,s_m,n_m,vx_mps,vy_mps,r_radps,delta_rad,T\n";

std::string rows(int n, double s0 = 1.0) {
  std::string out;
  for (int k = 0; k < n; ++k) {
    out += std::to_string(0.025 * k) + "," + std::to_string(s0 + 0.01 * k) + ",0,10,0,0,0,0\n";
  }
  return out;
}

class ApiLogsTest : public ApiTest {
 protected:
  api::ApiResponse upload(const std::string& body) {
    api::ApiRequest r;
    r.method = "POST";
    r.body = body;
    r.query["filename"] = "lap.csv";
    return api::createLog(ctx_, r);
  }
};

TEST_F(ApiLogsTest, ALogIsStoredWithItsFacts) {
  const api::ApiResponse r = upload("# a car's lap\n" + kHeader + rows(50));
  ASSERT_EQ(r.status, 201) << r.body;
  const json log = json::parse(r.body);
  EXPECT_EQ(log.at("name"), "lap");
  EXPECT_EQ(log.at("facts").at("rows"), 50);
  EXPECT_EQ(log.at("facts").at("columns").size(), 8u);
  EXPECT_EQ(log.at("facts").at("columns")[0], "time_s");
  EXPECT_NEAR(log.at("facts").at("s_max_m").get<double>(), 1.49, 1e-9);
  api::ApiRequest get;
  get.path_params["id"] = std::to_string(log.at("id").get<std::int64_t>());
  EXPECT_EQ(json::parse(api::getLog(ctx_, get).body).at("facts"), log.at("facts"));
}

TEST_F(ApiLogsTest, EveryBoundIsCheckedBeforeAnythingIsStored) {
  // Too many rows: the first row past the bound is named.
  const json many = problemOf([&] { upload(kHeader + rows(int(api::kMaxLogRows) + 1)); }, 400);
  EXPECT_EQ(many.value("type", ""), "/problems/unreadable_log") << many;
  EXPECT_EQ(many.at("line"), int(api::kMaxLogRows) + 2);
  EXPECT_NE(many.value("detail", "").find("more than 100000 rows"), std::string::npos) << many;
  const json inf = problemOf([&] { upload(kHeader + rows(3) + "0.1,1,0,inf,0,0,0,0\n"); }, 400);
  EXPECT_EQ(inf.at("line"), 5);
  const json ragged = problemOf([&] { upload(kHeader + rows(3) + "0.1,1,0\n"); }, 400);
  EXPECT_NE(ragged.value("detail", "").find("has 3 fields, the header 8"), std::string::npos);
  const json back = problemOf([&] { upload(kHeader + rows(3) + "0.01,1,0,10,0,0,0,0\n"); }, 400);
  EXPECT_NE(back.value("detail", "").find("column time_s"), std::string::npos) << back;
  const json no_rows = problemOf([&] { upload(kHeader); }, 400);
  EXPECT_NE(no_rows.value("detail", "").find("fewer than 2 rows"), std::string::npos);
  api::ApiRequest list;
  EXPECT_EQ(json::parse(api::listLogs(ctx_, list).body).at("items").size(), 0u);
}

TEST_F(ApiLogsTest, AnIdentifyJobNamesItsLogAndModel) {
  const std::int64_t track = uploadFsg();
  const std::int64_t log =
      json::parse(upload(kHeader + rows(10)).body).at("id").get<std::int64_t>();
  const api::ApiResponse r = api::createJob(
      ctx_, jsonRequest({{"type", "identify"}, {"track_id", track}, {"log_id", log}}));
  ASSERT_EQ(r.status, 202) << r.body;
  const json job = json::parse(r.body);
  EXPECT_EQ(job.at("type"), "identify");
  EXPECT_EQ(job.at("log_id"), log);
  EXPECT_EQ(job.at("options").at("model"), "car");
  // The identified car's LTO options are fixed when the job is queued, with this server's
  // bounds: the CPU limit of an LTO job queued here, not a worker's own default.
  const api::ApiResponse lto =
      api::createJob(ctx_, jsonRequest({{"type", "lto"}, {"track_id", track}}));
  ASSERT_EQ(lto.status, 202) << lto.body;
  EXPECT_EQ(job.at("options").at("lto").at("max_cpu_time_s"),
            json::parse(lto.body).at("options").at("max_cpu_time_s"));
  EXPECT_EQ(job.at("options").at("lto").at("model"), "car");
  EXPECT_TRUE(job.at("identified_vehicle_id").is_null());
  EXPECT_EQ(job.at("links").at("input_log"), "/v1/logs/" + std::to_string(log));
  const json bad_model = problemOf(
      [&] {
        api::createJob(ctx_, jsonRequest({{"type", "identify"},
                                          {"track_id", track},
                                          {"log_id", log},
                                          {"options", {{"model", "truck"}}}}));
      },
      400);
  EXPECT_EQ(bad_model.value("field", ""), "options.model") << bad_model;
  const json no_track = problemOf(
      [&] {
        api::createJob(ctx_, jsonRequest({{"type", "identify"}, {"log_id", log}}));
      },
      400);
  EXPECT_EQ(no_track.value("field", ""), "track_id") << no_track;
  // A log behind the start line (s < 0) is not of this track: refused before it is queued,
  // naming the row, like one past the track's end.
  const std::int64_t behind =
      json::parse(upload(kHeader + rows(10, -1.0)).body).at("id").get<std::int64_t>();
  const json off = problemOf(
      [&] {
        api::createJob(
            ctx_, jsonRequest({{"type", "identify"}, {"track_id", track}, {"log_id", behind}}));
      },
      422);
  EXPECT_EQ(off.value("type", ""), "/problems/log_not_of_track") << off;
  EXPECT_TRUE(off.contains("line")) << off;
}

}  // namespace
}  // namespace pitwall::testing
