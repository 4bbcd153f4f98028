#include <cmath>
#include <string>
#include <vector>

#include "api/deployment_handlers.hpp"
#include "api/job_handlers.hpp"
#include "api/job_options.hpp"
#include "api/result_handlers.hpp"
#include "storage/job_store.hpp"
#include "tests/service/api_test_fixture.hpp"

namespace pitwall::testing {
namespace {

using nlohmann::json;

class ApiJobsTest : public ApiTest {
 protected:
  json submit(const json& body, const std::string& key = "") {
    api::ApiRequest r = jsonRequest(body);
    if (!key.empty()) r.headers["idempotency-key"] = key;
    const api::ApiResponse response = api::createJob(ctx_, r);
    last_status_ = response.status;
    return json::parse(response.body);
  }
  int last_status_ = 0;
};

TEST_F(ApiJobsTest, LtoJobIsQueuedWithEveryDefaultSpelledOut) {
  const std::int64_t track = uploadFsg();
  const json job = submit({{"type", "lto"}, {"track_id", track}});
  EXPECT_EQ(last_status_, 202);
  EXPECT_EQ(job.at("state"), "queued");
  EXPECT_EQ(job.at("vehicle_id"), ctx_.defaultVehicleId());
  EXPECT_EQ(job.at("options").at("max_iterations"), 1000);
  EXPECT_TRUE(job.at("options").contains("nodes"));
}

TEST_F(ApiJobsTest, BadRequestsNameTheField) {
  const std::int64_t track = uploadFsg();
  auto fieldOf = [&](const json& body, int status) {
    return problemOf([&] { submit(body); }, status).value("field", "<none>");
  };
  EXPECT_EQ(fieldOf({{"track_id", track}}, 400), "type");
  EXPECT_EQ(fieldOf({{"type", "qp"}, {"track_id", track}}, 400), "type");
  EXPECT_EQ(fieldOf({{"type", "lto"}, {"track_id", "1"}}, 400), "track_id");
  EXPECT_EQ(fieldOf({{"type", "lto"}, {"track_id", track}, {"colour", "red"}}, 400), "colour");
  EXPECT_EQ(fieldOf({{"type", "lto"}, {"track_id", track}, {"options", {{"node", 10}}}}, 400),
            "options.node");
  EXPECT_EQ(fieldOf({{"type", "lto"}, {"track_id", track}, {"options", {{"nodes", -5}}}}, 400),
            "options.nodes");
  EXPECT_EQ(fieldOf({{"type", "lto"}, {"track_id", 999}}, 422), "track_id");
  EXPECT_EQ(fieldOf({{"type", "lto"}, {"track_id", track}, {"vehicle_id", 999}}, 422),
            "vehicle_id");
  EXPECT_EQ(fieldOf({{"type", "sim"}, {"track_id", track}}, 400), "lto_job_id");
  EXPECT_EQ(fieldOf({{"type", "sim"}, {"lto_job_id", 999}}, 422), "lto_job_id");
  api::ApiRequest list;
  EXPECT_TRUE(json::parse(api::listJobs(ctx_, list).body).at("items").empty());
}

// The list filters on every type the store holds (a sweep's parts too); any other type is a 400
// that names the ones there are.
TEST_F(ApiJobsTest, TheListFiltersOnEveryStoredTypeAndNamesThemForAnother) {
  for (const std::string& type : storage::storedJobTypes()) {
    api::ApiRequest list;
    list.query["type"] = type;
    EXPECT_EQ(api::listJobs(ctx_, list).status, 200) << type;
  }
  api::ApiRequest bogus;
  bogus.query["type"] = "qp";
  const json problem = problemOf([&] { api::listJobs(ctx_, bogus); }, 400);
  EXPECT_EQ(problem.value("parameter", ""), "type") << problem.dump();
  EXPECT_EQ(problem.value("detail", ""),
            "type must be one of lto, sim, sweep, frontier, identify, sweep_part, got 'qp'");
  // A part is not queued by a client.
  EXPECT_EQ(problemOf([&] { submit({{"type", "sweep_part"}, {"track_id", uploadFsg()}}); }, 400)
                .value("detail", ""),
            "type: must be one of lto, sim, sweep, frontier, identify, got \"sweep_part\"");
}

TEST_F(ApiJobsTest, ATrackNarrowerThanTheCarIsRefusedNamingWhere) {
  // A 30 m circle 1.6 m wide: the default car is 1.5 m wide, its corridor with the 10 cm edge
  // margins 1.7 m. FSG (3.3 m at its narrowest) is accepted without a rebuild (its stored
  // min_width_m), this one is rebuilt to name the spot.
  std::string csv = "# x_m,y_m,w_tr_right_m,w_tr_left_m\n";
  for (int i = 0; i < 80; ++i) {
    const double a = 2 * 3.14159265358979 * i / 80;
    csv += std::to_string(30 * std::cos(a)) + "," + std::to_string(30 * std::sin(a)) + ",0.8,0.8\n";
  }
  api::ApiRequest upload;
  upload.method = "POST";
  upload.body = csv;
  upload.query["filename"] = "narrow.csv";
  const api::ApiResponse created = createTrackCall(upload);
  ASSERT_EQ(created.status, 201) << created.body;
  const std::int64_t narrow = json::parse(created.body).at("id").get<std::int64_t>();
  const json p = problemOf([&] { submit({{"type", "lto"}, {"track_id", narrow}}); }, 422);
  EXPECT_EQ(p.value("type", ""), "/problems/track_too_narrow") << p;
  EXPECT_EQ(p.value("field", ""), "vehicle_id") << p;
  EXPECT_NE(p.value("detail", "").find("narrower than the car with its edge margins (1.70 m)"),
            std::string::npos)
      << p;
  submit({{"type", "lto"}, {"track_id", uploadFsg()}});
  EXPECT_EQ(last_status_, 202);
}

TEST_F(ApiJobsTest, SimNeedsASucceededLto) {
  const std::int64_t track = uploadFsg();
  const json lto = submit({{"type", "lto"}, {"track_id", track}});
  const json p = problemOf([&] { submit({{"type", "sim"}, {"lto_job_id", lto.at("id")}}); }, 409);
  EXPECT_EQ(p.at("state"), "queued");
}

// A sim job that names no model drives with its race line's: the LTO job's (paper for one stored
// before the option existed); one that names a model keeps it.
TEST_F(ApiJobsTest, SimJobTakesTheModelOfItsRaceLine) {
  const std::int64_t track = uploadFsg();
  const auto succeed = [&](const json& request) {
    const json job = submit(request);
    storage::JobStore jobs(ctx_.db());
    const auto claimed = jobs.claimNext();
    storage::JobOutcome outcome;
    outcome.state = storage::JobState::Succeeded;
    outcome.files.push_back({api::kRaceLineJsonFile, "application/json", "{\"points\":[]}", "d"});
    EXPECT_TRUE(jobs.finish(claimed->id, claimed->attempts, outcome));
    return job.at("id").get<std::int64_t>();
  };
  const std::int64_t paper_line =
      succeed({{"type", "lto"}, {"track_id", track}, {"options", {{"model", "paper"}}}});
  const std::int64_t car_line = succeed({{"type", "lto"}, {"track_id", track}});
  EXPECT_EQ(submit({{"type", "sim"}, {"lto_job_id", paper_line}}).at("options").at("model"),
            "paper");
  EXPECT_EQ(submit({{"type", "sim"}, {"lto_job_id", car_line}}).at("options").at("model"), "car");
  EXPECT_EQ(submit({{"type", "sim"},
                    {"lto_job_id", paper_line},
                    {"options", {{"model", "car"}, {"laps", 2}}}})
                .at("options")
                .at("model"),
            "car");
  // The rule itself, on stored options: one without the key was the paper's.
  EXPECT_EQ(api::simOptionsOnLine(json::object(), json::object()).at("model"), "paper");
  EXPECT_EQ(api::simOptionsOnLine({{"laps", 3}}, {{"model", "car"}}).at("model"), "car");
  EXPECT_EQ(api::simOptionsOnLine({{"model", "paper"}}, {{"model", "car"}}).at("model"), "paper");
  // A null model is the default spelled out: the line's, and the observer follows it.
  const json spelled =
      submit({{"type", "sim"}, {"lto_job_id", paper_line}, {"options", {{"model", nullptr}}}});
  EXPECT_EQ(spelled.at("options").at("model"), "paper");
  EXPECT_EQ(spelled.at("options").at("grip_observer"), false);
}

TEST_F(ApiJobsTest, IdempotentRetryReturnsTheSameJob) {
  const std::int64_t track = uploadFsg();
  const json first = submit({{"type", "lto"}, {"track_id", track}}, "nightly-1");
  // Same request spelled differently: defaults written out.
  const json again = submit(
      {{"type", "lto"}, {"track_id", track}, {"options", {{"max_iterations", 1000}}}}, "nightly-1");
  EXPECT_EQ(last_status_, 200);
  EXPECT_EQ(again.at("id"), first.at("id"));
  const json p = problemOf(
      [&] {
        submit({{"type", "lto"}, {"track_id", track}, {"options", {{"nodes", 500}}}}, "nightly-1");
      },
      422);
  EXPECT_EQ(p.at("type"), "/problems/idempotency_key_reused");
}

TEST_F(ApiJobsTest, ListFiltersAndCursor) {
  const std::int64_t track = uploadFsg();
  for (int i = 0; i < 5; ++i) submit({{"type", "lto"}, {"track_id", track}});
  api::ApiRequest page;
  page.query["limit"] = "2";
  const json p1 = json::parse(api::listJobs(ctx_, page).body);
  ASSERT_EQ(p1.at("items").size(), 2u);
  page.query["cursor"] = p1.at("next_cursor").get<std::string>();
  const json p2 = json::parse(api::listJobs(ctx_, page).body);
  EXPECT_LT(p2.at("items")[0].at("id").get<int>(), p1.at("items")[1].at("id").get<int>());
  page.query["cursor"] = p2.at("next_cursor").get<std::string>();
  const json p3 = json::parse(api::listJobs(ctx_, page).body);
  EXPECT_EQ(p3.at("items").size(), 1u);
  EXPECT_TRUE(p3.at("next_cursor").is_null());

  api::ApiRequest bad;
  bad.query["state"] = "done";
  EXPECT_EQ(problemOf([&] { api::listJobs(ctx_, bad); }, 400).at("parameter"), "state");
  bad.query = {{"limit", "0"}};
  EXPECT_EQ(problemOf([&] { api::listJobs(ctx_, bad); }, 400).at("parameter"), "limit");
  bad.query = {{"cursor", "abc"}};
  EXPECT_EQ(problemOf([&] { api::listJobs(ctx_, bad); }, 400).at("parameter"), "cursor");
}

TEST_F(ApiJobsTest, CancelQueuedJobAndRefuseFinished) {
  const std::int64_t track = uploadFsg();
  const json job = submit({{"type", "lto"}, {"track_id", track}});
  api::ApiRequest r;
  r.path_params["id"] = std::to_string(job.at("id").get<int>());
  const api::ApiResponse cancelled = api::cancelJob(ctx_, r);
  EXPECT_EQ(cancelled.status, 200);
  EXPECT_EQ(json::parse(cancelled.body).at("state"), "cancelled");
  EXPECT_EQ(problemOf([&] { api::cancelJob(ctx_, r); }, 409).at("state"), "cancelled");
  r.path_params["id"] = "12345";
  problemOf([&] { api::cancelJob(ctx_, r); }, 404);
}

TEST_F(ApiJobsTest, RaceLineOfAnUnfinishedJobSaysWhy) {
  const std::int64_t track = uploadFsg();
  const json job = submit({{"type", "lto"}, {"track_id", track}});
  api::ApiRequest r;
  r.path_params["id"] = std::to_string(job.at("id").get<int>());
  const json p = problemOf([&] { api::getJobRaceLine(ctx_, r); }, 404);
  EXPECT_NE(p.at("detail").get<std::string>().find("queued"), std::string::npos);
  r.query["format"] = "pdf";
  EXPECT_EQ(problemOf([&] { api::getJobRaceLine(ctx_, r); }, 400).at("parameter"), "format");
}

TEST_F(ApiJobsTest, RaceLineServesStoredBytesWithETag) {
  const std::int64_t track = uploadFsg();
  const json job = submit({{"type", "lto"}, {"track_id", track}});
  storage::JobStore jobs(ctx_.db());
  const auto claimed = jobs.claimNext();
  storage::JobOutcome outcome;
  outcome.state = storage::JobState::Succeeded;
  outcome.files.push_back({api::kRaceLineTumFile, "text/csv", "# tum\n1;2\n", "d1"});
  outcome.files.push_back({api::kRaceLineJsonFile, "application/json", "{\"points\":[]}", "d2"});
  ASSERT_TRUE(jobs.finish(claimed->id, claimed->attempts, outcome));

  api::ApiRequest r;
  r.path_params["id"] = std::to_string(job.at("id").get<int>());
  const api::ApiResponse tum = api::getJobRaceLine(ctx_, r);
  EXPECT_EQ(tum.body, "# tum\n1;2\n");
  r.headers["accept"] = "application/json";
  const api::ApiResponse js = api::getJobRaceLine(ctx_, r);
  EXPECT_EQ(js.content_type, "application/json");
  r.headers["if-none-match"] = "\"d2\"";
  EXPECT_EQ(api::getJobRaceLine(ctx_, r).status, 304);

  api::ApiRequest by_track;
  by_track.path_params["id"] = std::to_string(track);
  EXPECT_EQ(api::getTrackRaceLine(ctx_, by_track).body, "# tum\n1;2\n");
  by_track.query["vehicle_id"] = "77";
  problemOf([&] { api::getTrackRaceLine(ctx_, by_track); }, 404);
}

TEST_F(ApiJobsTest, PinnedRaceLineIsWhatTheCarGetsUntilRepinned) {
  const std::int64_t track = uploadFsg();
  storage::JobStore jobs(ctx_.db());
  auto solveFake = [&](const std::string& content) {
    const json job = submit({{"type", "lto"}, {"track_id", track}});
    const auto claimed = jobs.claimNext();
    storage::JobOutcome outcome;
    outcome.state = storage::JobState::Succeeded;
    outcome.result = "{\"solver_version\":\"test\"}";
    outcome.files.push_back({api::kRaceLineTumFile, "text/csv", content, content + "-hash"});
    EXPECT_TRUE(jobs.finish(claimed->id, claimed->attempts, outcome));
    return job.at("id").get<std::int64_t>();
  };
  const std::int64_t first = solveFake("first");
  const std::int64_t second = solveFake("second");
  api::ApiRequest get;
  get.path_params["id"] = std::to_string(track);
  EXPECT_EQ(api::getTrackRaceLine(ctx_, get).body, "second");  // nothing pinned: newest

  api::ApiRequest pin = jsonRequest({{"job_id", first}, {"note", "race day"}});
  pin.path_params["id"] = std::to_string(track);
  EXPECT_EQ(api::pinDeployment(ctx_, pin).status, 201);
  solveFake("third");
  const api::ApiResponse car = api::getTrackRaceLine(ctx_, get);
  EXPECT_EQ(car.body, "first");
  auto header = [&](const std::string& name) {
    for (const auto& [k, v] : car.headers) {
      if (k == name) return v;
    }
    return std::string("<missing>");
  };
  EXPECT_EQ(header("X-Pitwall-Job-Id"), std::to_string(first));
  EXPECT_EQ(header("X-Pitwall-Deployed"), "true");
  EXPECT_EQ(header("X-Pitwall-Solver-Version"), "test");
  EXPECT_EQ(header("X-Content-SHA256"), "first-hash");

  api::ApiRequest repin = jsonRequest({{"job_id", second}});
  repin.path_params["id"] = std::to_string(track);
  api::pinDeployment(ctx_, repin);
  EXPECT_EQ(api::getTrackRaceLine(ctx_, get).body, "second");
  const json d = json::parse(api::getDeployment(ctx_, get).body);
  EXPECT_EQ(d.at("current").at("job_id"), second);
  EXPECT_EQ(d.at("history").size(), 2u);

  const json queued = submit({{"type", "lto"}, {"track_id", track}});
  api::ApiRequest bad = jsonRequest({{"job_id", queued.at("id")}});
  bad.path_params["id"] = std::to_string(track);
  problemOf([&] { api::pinDeployment(ctx_, bad); }, 409);
  bad = jsonRequest({{"job_id", 9999}});
  bad.path_params["id"] = std::to_string(track);
  EXPECT_EQ(problemOf([&] { api::pinDeployment(ctx_, bad); }, 422).at("field"), "job_id");
}

}  // namespace
}  // namespace pitwall::testing

namespace pitwall::testing {
namespace {

TEST_F(ApiJobsTest, SimOptionsDefaultToTheFullPlantWithDelayCompensation) {
  const json defaults = api::normalizeSimOptions(json::object());
  EXPECT_EQ(defaults.at("plant"), "full");
  EXPECT_EQ(defaults.at("delay_steps"), kFullPlantDelaySteps);
  EXPECT_TRUE(defaults.at("plant_vehicle_id").is_null());
  EXPECT_EQ(defaults.at("grip_scale"), 1.0);
  EXPECT_EQ(api::simOptionsFromJson(api::normalizeSimOptions({{"grip_scale", 0.9}})).mpc.grip_scale,
            0.9);
  // The grip observer follows the model unless the job says (on with the default, car); a
  // stored job without the key drove without it.
  EXPECT_EQ(defaults.at("grip_observer"), true);
  EXPECT_EQ(api::normalizeSimOptions({{"model", "paper"}}).at("grip_observer"), false);
  const json car = api::normalizeSimOptions({{"model", "car"}});
  EXPECT_EQ(car.at("grip_observer"), true);
  EXPECT_EQ(api::simOptionsFromJson(car).mpc.grip_observer, true);
  EXPECT_EQ(api::simOptionsFromJson(
                api::normalizeSimOptions({{"model", "car"}, {"grip_observer", false}}))
                .mpc.grip_observer,
            false);
  json stored = car;
  stored.erase("grip_observer");
  EXPECT_EQ(api::simOptionsFromJson(stored).mpc.grip_observer, false);
  const api::SimJobOptions full = api::simOptionsFromJson(defaults);
  EXPECT_EQ(full.sim.plant, PlantKind::Full);
  EXPECT_EQ(full.mpc.delay_steps, kFullPlantDelaySteps);
  // The margin is the vehicle's edge margin (the corridor of its race line) unless a job says.
  EXPECT_TRUE(defaults.at("track_margin_m").is_null());
  EXPECT_FALSE(full.mpc.track_margin_m.has_value());
  EXPECT_EQ(defaults.at("actuator"), "rates");
  EXPECT_EQ(full.sim.actuator, ActuatorInput::Rates);
  const api::SimJobOptions targets =
      api::simOptionsFromJson(api::normalizeSimOptions({{"actuator", "targets"}}));
  EXPECT_EQ(targets.sim.actuator, ActuatorInput::Targets);
  EXPECT_EQ(targets.mpc.actuator, ActuatorInput::Targets);
  EXPECT_EQ(full.mpc.model_wheel_inertia, kFullPlantModelWheelInertia);
  EXPECT_EQ(full.mpc.model_steering_lag, kFullPlantModelSteeringLag);
  EXPECT_EQ(full.mpc.steering_rate_weight_scale, kFullPlantSteeringRateWeightScale);
  const json model = api::normalizeSimOptions({{"plant", "model"}});
  EXPECT_EQ(model.at("delay_steps"), 0);
  // On the model plant the controller plans without the full plant's settings (no wheel inertia,
  // lag or steering weight: the paper's cost), with the job's model, car by default.
  EXPECT_EQ(api::simOptionsFromJson(model).mpc.model, ModelKind::Car);
  EXPECT_FALSE(api::simOptionsFromJson(model).mpc.model_wheel_inertia);
  EXPECT_FALSE(api::simOptionsFromJson(model).mpc.model_steering_lag);
  EXPECT_EQ(api::simOptionsFromJson(model).mpc.steering_rate_weight_scale, 1.0);
  EXPECT_FALSE(api::simOptionsFromJson(model).mpc.track_margin_m.has_value());
  EXPECT_EQ(api::simOptionsFromJson(api::normalizeSimOptions({{"track_margin_m", 0.2}}))
                .mpc.track_margin_m,
            0.2);
  EXPECT_EQ(api::simOptionsFromJson(model).sim.plant, PlantKind::Model);
  // A job stored before the option existed ran on the model and says so.
  json old = defaults;
  old.erase("plant");
  old.erase("delay_steps");
  old.erase("track_margin_m");
  old.erase("actuator");
  EXPECT_EQ(api::simOptionsFromJson(old).sim.plant, PlantKind::Model);
  EXPECT_FALSE(api::simOptionsFromJson(old).mpc.track_margin_m.has_value());
  EXPECT_EQ(api::simOptionsFromJson(old).sim.actuator, ActuatorInput::Rates);
  EXPECT_EQ(problemOf(
                [] {
                  api::normalizeSimOptions({{"plant", "car"}});
                },
                400)
                .at("field"),
            "options.plant");
  EXPECT_EQ(problemOf(
                [] {
                  api::normalizeSimOptions({{"plant_vehicle_id", 0}});
                },
                400)
                .at("field"),
            "options.plant_vehicle_id");
  EXPECT_EQ(problemOf(
                [] {
                  api::normalizeSimOptions({{"delay_steps", 17}});
                },
                400)
                .at("field"),
            "options.delay_steps");
  EXPECT_EQ(problemOf(
                [] {
                  api::normalizeSimOptions({{"track_margin_m", -0.1}});
                },
                400)
                .at("field"),
            "options.track_margin_m");
  EXPECT_EQ(problemOf(
                [] {
                  api::normalizeSimOptions({{"actuator", "angles"}});
                },
                400)
                .at("field"),
            "options.actuator");
}

// The model option of both job types: car by default, paper on request, paper for jobs stored
// before it existed, anything else refused naming the field.
TEST_F(ApiJobsTest, ModelOptionChoosesTheEquationsOfBothLevels) {
  std::vector<CenterlinePoint> circle;
  for (int i = 0; i < 120; ++i) {
    const double a = 2.0 * M_PI * i / 120;
    circle.push_back({20.0 * std::cos(a), 20.0 * std::sin(a), 2.0, 2.0});
  }
  const Track track = Track::fromCenterline(circle);
  const json lto_defaults = api::normalizeLtoOptions(json::object());
  EXPECT_EQ(lto_defaults.at("model"), "car");
  EXPECT_EQ(api::ltoOptionsFromJson(lto_defaults, track).model, ModelKind::Car);
  EXPECT_EQ(api::ltoOptionsFromJson(api::normalizeLtoOptions({{"model", "paper"}}), track).model,
            ModelKind::Paper);
  json old_lto = lto_defaults;
  old_lto.erase("model");
  EXPECT_EQ(api::ltoOptionsFromJson(old_lto, track).model, ModelKind::Paper);
  EXPECT_EQ(problemOf(
                [] {
                  api::normalizeLtoOptions({{"model", "bicycle"}});
                },
                400)
                .at("field"),
            "options.model");

  const json sim_defaults = api::normalizeSimOptions(json::object());
  EXPECT_EQ(sim_defaults.at("model"), "car");
  EXPECT_EQ(api::simOptionsFromJson(sim_defaults).mpc.model, ModelKind::Car);
  EXPECT_EQ(api::simOptionsFromJson(sim_defaults).sim.model, ModelKind::Car);
  const api::SimJobOptions paper =
      api::simOptionsFromJson(api::normalizeSimOptions({{"model", "paper"}}));
  EXPECT_EQ(paper.mpc.model, ModelKind::Paper);
  EXPECT_EQ(paper.sim.model, ModelKind::Paper);
  json old_sim = sim_defaults;
  old_sim.erase("model");
  EXPECT_EQ(api::simOptionsFromJson(old_sim).mpc.model, ModelKind::Paper);
  EXPECT_EQ(problemOf(
                [] {
                  api::normalizeSimOptions({{"model", 1}});
                },
                400)
                .at("field"),
            "options.model");
}

}  // namespace
}  // namespace pitwall::testing
