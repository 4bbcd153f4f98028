// The identify job end to end: a lap the full plant drove with 10% less grip than the job's car,
// its log uploaded, the car identified from it (judged against the plant's car, which the
// identification never sees), stored as a new vehicle linked to its parent, log and job, with
// its race line and residuals; the identifier's refusals fail the job and store nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "tests/integration/server_fixture.hpp"

namespace pitwall::testing {
namespace {

class IdentifyJobTest : public FsgServerTest {
 protected:
  json post(const std::string& path, const std::string& body, const std::string& type,
            int expected) {
    const auto r = client().Post(path.c_str(), body, type.c_str());
    EXPECT_TRUE(r && r->status == expected) << path << ": " << describe(r);
    return r ? json::parse(r->body, nullptr, false) : json();
  }
  std::int64_t uploadLog(const std::string& csv) {
    return post("/v1/logs?name=lap1&filename=lap1.csv", csv, "text/csv", 201)
        .value("id", std::int64_t{0});
  }
  json identify(std::int64_t log_id) {
    const auto r =
        postJob(client(), {{"type", "identify"}, {"track_id", track_id_}, {"log_id", log_id}});
    EXPECT_TRUE(r && r->status == 202) << describe(r);
    return waitForTerminal(client(), bodyJson(r).at("id").get<std::int64_t>());
  }
  std::size_t vehicleCount() { return listItems(client(), "/v1/vehicles").size(); }
};

// The rms of one column of the residuals CSV, recomputed from the rows.
double columnRms(const std::string& csv, std::size_t column) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  double sum = 0.0;
  int n = 0;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string cell;
    for (std::size_t c = 0; c <= column; ++c) std::getline(fields, cell, ',');
    const double v = std::stod(cell);
    sum += v * v;
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : NAN;
}

TEST_F(IdentifyJobTest, ALapOnALessGrippyCarGivesItsGripAsAStoredVehicleWithItsLine) {
  const json nominal_car = json::parse(client().Get("/v1/vehicles/1")->body).at("params");
  const double nominal_d = nominal_car.at("tire_front").at("D").get<double>();
  json less_grip = nominal_car;
  less_grip["name"] = "less grip";
  less_grip["tire_front"]["D"] = 0.9 * nominal_d;
  less_grip["tire_rear"]["D"] = 0.9 * nominal_car.at("tire_rear").at("D").get<double>();
  const std::int64_t plant =
      post("/v1/vehicles", less_grip.dump(), "application/json", 201).at("id").get<std::int64_t>();

  const json lto = runLto(track_id_);
  ASSERT_EQ(lto.value("state", ""), "succeeded") << lto.dump();
  const auto sim_r = postJob(client(), {{"type", "sim"},
                                        {"lto_job_id", lto["id"]},
                                        {"options", {{"plant_vehicle_id", plant}, {"laps", 1}}}});
  ASSERT_TRUE(sim_r && sim_r->status == 202) << describe(sim_r);
  const json sim = waitForTerminal(client(), bodyJson(sim_r).at("id").get<std::int64_t>());
  ASSERT_EQ(sim.value("state", ""), "succeeded") << sim.dump();
  const auto sim_log = client().Get("/v1/jobs/" + std::to_string(sim["id"].get<int>()) + "/log");
  ASSERT_TRUE(sim_log && sim_log->status == 200) << describe(sim_log);

  const std::int64_t log_id = uploadLog(sim_log->body);
  const json log = json::parse(client().Get("/v1/logs/" + std::to_string(log_id))->body);
  EXPECT_GT(log["facts"]["rows"].get<int>(), 600) << log.dump();
  const std::size_t vehicles_before = vehicleCount();

  const json job = identify(log_id);
  ASSERT_EQ(job.value("state", ""), "succeeded") << job.dump();
  const json& result = job.at("result");
  EXPECT_EQ(result.at("status"), "identified");
  EXPECT_EQ(result.at("model"), "car");
  EXPECT_EQ(job.at("log_id"), log_id);
  // Against the plant's car, which the job was not told of.
  for (const json& p : result.at("identification").at("parameters")) {
    const std::string key = p.at("key");
    const double truth =
        key == "mass_kg" ? nominal_car.at("mass_kg").get<double>() : 0.9 * nominal_d;
    const double tolerance = key == "mass_kg" ? 0.05 : 0.03;
    EXPECT_LT(std::fabs(p.at("value").get<double>() / truth - 1.0), tolerance) << p.dump();
    EXPECT_LT(p.at("ci95")[0].get<double>(), p.at("value").get<double>());
    EXPECT_GT(p.at("ci95")[1].get<double>(), p.at("value").get<double>());
    EXPECT_DOUBLE_EQ(p.at("nominal").get<double>(),
                     key == "mass_kg"        ? nominal_car.at("mass_kg").get<double>()
                     : key == "tire_front.D" ? nominal_d
                                             : nominal_car.at("tire_rear").at("D").get<double>());
  }

  // The stored car and its links.
  ASSERT_TRUE(job.at("identified_vehicle_id").is_number()) << job.dump();
  const std::int64_t vehicle_id = job.at("identified_vehicle_id");
  EXPECT_EQ(result.at("identified_vehicle_id"), vehicle_id);
  EXPECT_EQ(vehicleCount(), vehicles_before + 1);
  const json vehicle =
      json::parse(client().Get("/v1/vehicles/" + std::to_string(vehicle_id))->body);
  EXPECT_EQ(vehicle.at("identified").at("parent_vehicle_id"), 1);
  EXPECT_EQ(vehicle.at("identified").at("log_id"), log_id);
  EXPECT_EQ(vehicle.at("identified").at("job_id"), job.at("id"));
  EXPECT_DOUBLE_EQ(vehicle.at("params").at("tire_front").at("D").get<double>(),
                   result.at("identification").at("parameters")[0].at("value").get<double>());
  // The result fetched on its own says the same.
  const json fetched = json::parse(
      client().Get("/v1/jobs/" + std::to_string(job["id"].get<int>()) + "/result")->body);
  EXPECT_EQ(fetched.at("identified_vehicle_id"), vehicle_id);

  // Its race line: slower than the file's car's, as a car with less grip is.
  const auto line =
      client().Get("/v1/jobs/" + std::to_string(job["id"].get<int>()) + "/raceline?format=tum");
  ASSERT_TRUE(line && line->status == 200) << describe(line);
  EXPECT_GT(result.at("lap_time_s").get<double>(),
            1.02 * lto.at("result").at("lap_time_s").get<double>());

  // The residuals, recomputed from the rows, are the result's rms; the fit explains the lateral
  // acceleration better than the file's values do.
  const auto residuals =
      client().Get("/v1/jobs/" + std::to_string(job["id"].get<int>()) + "/residuals");
  ASSERT_TRUE(residuals && residuals->status == 200) << describe(residuals);
  const json& channels = result.at("identification").at("residuals");
  ASSERT_EQ(channels.size(), 3u);
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_NEAR(columnRms(residuals->body, 1 + c), channels[c].at("rms_nominal").get<double>(),
                1e-3 * (1.0 + channels[c].at("rms_nominal").get<double>()))
        << channels[c].dump();
    EXPECT_NEAR(columnRms(residuals->body, 4 + c), channels[c].at("rms_identified").get<double>(),
                1e-3 * (1.0 + channels[c].at("rms_identified").get<double>()))
        << channels[c].dump();
  }
  EXPECT_LT(channels[1].at("rms_identified").get<double>(),
            channels[1].at("rms_nominal").get<double>());

  // Its progress only goes forward: the fit, then its LTO's iterations from where the fit left.
  const SseStream stream = readEvents(port(), job.at("id").get<std::int64_t>());
  double progress = 0.0;
  bool identified_event = false;
  int iterations = 0;
  for (const SseEvent& e : stream.events) {
    if (e.event == "identified") identified_event = true;
    if (e.event != "iteration") continue;
    ++iterations;
    EXPECT_TRUE(identified_event) << "an LTO iteration before the fit's event";
    const double p = json::parse(e.data).at("progress").get<double>();
    EXPECT_GE(p, progress) << "progress went back at iteration event " << iterations;
    EXPECT_GE(p, 0.1) << e.data;
    progress = p;
  }
  EXPECT_GT(iterations, 5);
}

TEST_F(IdentifyJobTest, RefusalsFailTheJobWithTheirMessageAndStoreNothing) {
  // 100 rows at 25 ms: fewer usable rows than a lap.
  std::string short_log = "time_s,s_m,n_m,vx_mps,vy_mps,r_radps,delta_rad,T\n";
  // 400 rows driving straight on at 10 m/s: no corner shows the grip.
  std::string straight = short_log;
  for (int k = 0; k < 400; ++k) {
    char row[160];
    std::snprintf(row, sizeof row, "%.3f,%.3f,0,10,0,0,0,0.05\n", 0.025 * k, 1.0 + 0.25 * k);
    if (k < 100) short_log += row;
    straight += row;
  }
  const std::size_t vehicles_before = vehicleCount();
  const json too_short = identify(uploadLog(short_log));
  EXPECT_EQ(too_short.value("state", ""), "failed") << too_short.dump();
  EXPECT_NE(too_short.value("error", "").find("identification refused: the log has"),
            std::string::npos)
      << too_short.dump();
  EXPECT_NE(too_short.value("error", "").find("usable rows"), std::string::npos);
  EXPECT_EQ(too_short.at("result").at("status"), "failed");

  const json undetermined = identify(uploadLog(straight));
  EXPECT_EQ(undetermined.value("state", ""), "failed") << undetermined.dump();
  EXPECT_NE(undetermined.value("error", "").find("tire_front.D"), std::string::npos)
      << undetermined.dump();
  EXPECT_TRUE(undetermined.at("identified_vehicle_id").is_null());
  EXPECT_EQ(vehicleCount(), vehicles_before);
  EXPECT_TRUE(isProblem(
      client().Get("/v1/jobs/" + std::to_string(undetermined["id"].get<int>()) + "/raceline"), 404,
      "no_result"));
  EXPECT_TRUE(isProblem(
      client().Get("/v1/jobs/" + std::to_string(undetermined["id"].get<int>()) + "/residuals"), 404,
      "no_result"));
}

TEST_F(IdentifyJobTest, BadLogsAreRefusedBeforeAnyWorkNamingWhere) {
  const std::string header = "time_s,s_m,n_m,vx_mps,vy_mps,r_radps,delta_rad,T\n";
  const auto r1 =
      client().Post("/v1/logs", header + "0,1,0,10,0,0,0,0\n0.025,1,0,nan,0,0,0,0\n", "text/csv");
  ASSERT_TRUE(isProblem(r1, 400, "unreadable_log"));
  EXPECT_EQ(bodyJson(r1).at("line"), 3);
  EXPECT_NE(bodyJson(r1).at("detail").get<std::string>().find("column vx_mps"), std::string::npos);
  const auto r2 = client().Post("/v1/logs", "time_s,s_m\n0,1\n0.025,2\n", "text/csv");
  ASSERT_TRUE(isProblem(r2, 400, "unreadable_log"));
  EXPECT_NE(bodyJson(r2).at("detail").get<std::string>().find("no column n_m"), std::string::npos);
  EXPECT_TRUE(isProblem(client().Post("/v1/logs", "", "text/csv"), 400, "empty_upload"));
  // A log of a longer track: s beyond FSG's length, found when the job is asked for.
  const std::int64_t far = uploadLog(header + "0,1,0,10,0,0,0,0\n0.025,5000,0,10,0,0,0,0\n");
  const auto job =
      postJob(client(), {{"type", "identify"}, {"track_id", track_id_}, {"log_id", far}});
  ASSERT_TRUE(isProblem(job, 422, "log_not_of_track"));
  EXPECT_EQ(bodyJson(job).at("line"), 3);
  EXPECT_TRUE(isProblem(postJob(client(), {{"type", "identify"}, {"track_id", track_id_}}), 400,
                        "invalid_field"));
  EXPECT_TRUE(
      isProblem(postJob(client(), {{"type", "identify"}, {"track_id", track_id_}, {"log_id", 999}}),
                422, "unknown_reference"));
  EXPECT_TRUE(
      isProblem(postJob(client(), {{"type", "lto"}, {"track_id", track_id_}, {"log_id", far}}), 400,
                "invalid_field"));
  EXPECT_EQ(listItems(client(), "/v1/jobs?type=identify").size(), 0u);
}

}  // namespace
}  // namespace pitwall::testing
