#include "clients/regress/regress_runner.hpp"

#include <fstream>
#include <sstream>

#include "api/job_options.hpp"
#include "clients/cli/job_progress.hpp"
#include "clients/cli/server_client.hpp"
#include "solver/lto/lto_solver.hpp"
#include "solver/mpc/closed_loop.hpp"
#include "solver/raceline/race_line.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_source.hpp"
#include "solver/vehicle/corridor.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "solver/vehicle/vehicle_json.hpp"
#include "storage/content_hash.hpp"

namespace pitwall::regress {

namespace {

std::optional<double> firstLap(const nlohmann::json& laps) {
  if (!laps.is_array() || laps.empty()) return std::nullopt;
  return laps[0].get<double>();
}

CaseResult solveLocally(const RegressCase& c) {
  CaseResult r;
  r.name = c.name;
  try {
    const VehicleParams vehicle =
        c.vehicle_path ? loadVehicleFile(*c.vehicle_path) : defaultVehicle();
    const Track track = Track::fromSource(loadTrackFile(c.track_path));
    checkTrackFitsCar(track, corridorWidth(corridorOf(vehicle)));
    const nlohmann::json lto_options = api::normalizeLtoOptions(c.lto_options);
    const LtoOptions options = api::ltoOptionsFromJson(lto_options, track);
    r.model = toString(options.model);
    const LtoResult lto = solveLto(track, vehicle, options);
    r.status = toString(lto.status);
    r.solve_time_s = lto.solve_time_s;
    r.iterations = lto.iterations;
    if (!lto.solved()) {
      r.error = lto.message;
      return r;
    }
    r.lap_time_s = lto.lap_time_s;
    r.max_path_accel_excess = lto.max_path_accel_excess;
    if (c.sim_options) {
      // As a sim job on the case's LTO job would: the controller's model the line's unless the
      // case says.
      const api::SimJobOptions o = api::simOptionsFromJson(
          api::normalizeSimOptions(api::simOptionsOnLine(*c.sim_options, lto_options)));
      const SimResult result = runClosedLoop(track, vehicle, raceLineFromResult(lto), o);
      if (!result.lap_times_s.empty()) r.sim_lap_time_s = result.lap_times_s.front();
      if (result.status != SimStatus::Completed) r.error = "sim " + result.message;
    }
  } catch (const std::exception& e) {
    r.status = "error";
    r.error = e.what();
  }
  return r;
}

}  // namespace

std::vector<CaseResult> runLocal(const Suite& suite, const CaseLog& log) {
  std::vector<CaseResult> out;
  for (const RegressCase& c : suite.cases) {
    out.push_back(solveLocally(c));
    const CaseResult& r = out.back();
    std::ostringstream line;
    line << c.name << ": " << r.status;
    if (!r.model.empty()) line << " (model " << r.model << ")";
    if (r.lap_time_s) line << ", lap " << *r.lap_time_s << " s";
    if (r.solve_time_s) line << ", solve " << *r.solve_time_s << " s";
    if (r.sim_lap_time_s) line << ", closed-loop lap " << *r.sim_lap_time_s << " s";
    if (!r.error.empty()) line << " (" << r.error << ")";
    log(line.str());
  }
  return out;
}

std::vector<CaseResult> runOnServer(cli::ServerClient& client, const Suite& suite,
                                    const std::string& run_key, const CaseLog& log) {
  // Tracks already on the server are found by content hash instead of uploaded again.
  std::map<std::string, std::int64_t> tracks_by_hash;
  // Held in a variable: a range-for over a member of the temporary would dangle.
  const nlohmann::json known_tracks = client.getJson("/v1/tracks?limit=200");
  for (const nlohmann::json& t : known_tracks.at("items")) {
    tracks_by_hash.emplace(t.at("source_sha256").get<std::string>(),
                           t.at("id").get<std::int64_t>());
  }
  std::map<std::string, std::int64_t> vehicles_by_path;
  struct Pending {
    const RegressCase* c;
    std::int64_t job_id;
    std::optional<std::int64_t> sim_job_id;
  };
  std::vector<Pending> pending;
  for (const RegressCase& c : suite.cases) {
    const std::string content = cli::readFileBytes(c.track_path);
    const std::string hash = storage::sha256Hex(content);
    if (!tracks_by_hash.count(hash)) {
      tracks_by_hash[hash] =
          client.uploadTrackFile(c.track_path, c.name).track.at("id").get<std::int64_t>();
    }
    nlohmann::json request = {
        {"type", "lto"}, {"track_id", tracks_by_hash[hash]}, {"options", c.lto_options}};
    if (c.vehicle_path) {
      if (!vehicles_by_path.count(*c.vehicle_path)) {
        vehicles_by_path[*c.vehicle_path] =
            client.uploadVehicleFile(*c.vehicle_path).at("id").get<std::int64_t>();
      }
      request["vehicle_id"] = vehicles_by_path[*c.vehicle_path];
    }
    const nlohmann::json job =
        client.postJson("/v1/jobs", request, "regress/" + run_key + "/" + c.name);
    pending.push_back({&c, job.at("id").get<std::int64_t>(), std::nullopt});
  }
  std::vector<CaseResult> out;
  for (Pending& p : pending) {
    const nlohmann::json job = cli::waitForJob(client, p.job_id, std::nullopt, true);
    CaseResult r;
    r.name = p.c->name;
    r.job_id = p.job_id;
    const nlohmann::json& result = job.at("result");
    r.status = result.is_object() ? result.value("status", job.at("state").get<std::string>())
                                  : job.at("state").get<std::string>();
    if (result.is_object()) {
      if (const auto m = result.find("model"); m != result.end() && m->is_string()) {
        r.model = m->get<std::string>();
      }
      if (result.contains("solve_time_s")) r.solve_time_s = result.at("solve_time_s").get<double>();
      if (result.contains("iterations")) r.iterations = result.at("iterations").get<int>();
      if (result.contains("max_path_accel_excess") &&
          result.at("max_path_accel_excess").is_number()) {
        r.max_path_accel_excess = result.at("max_path_accel_excess").get<double>();
      }
    }
    if (job.at("state") == "succeeded") {
      r.lap_time_s = result.at("lap_time_s").get<double>();
      if (p.c->sim_options) {
        const nlohmann::json sim = client.postJson(
            "/v1/jobs", {{"type", "sim"}, {"lto_job_id", p.job_id}, {"options", *p.c->sim_options}},
            "regress/" + run_key + "/" + p.c->name + "/sim");
        const nlohmann::json done =
            cli::waitForJob(client, sim.at("id").get<std::int64_t>(), std::nullopt, true);
        if (done.at("result").is_object()) {
          r.sim_lap_time_s = firstLap(done.at("result").value("lap_times_s", nlohmann::json()));
        }
        if (done.at("state") != "succeeded") r.error = "sim " + done.at("error").get<std::string>();
      }
    } else {
      r.error = job.at("error").is_string() ? job.at("error").get<std::string>()
                                            : job.at("state").get<std::string>();
    }
    std::ostringstream line;
    line << r.name << ": " << r.status << " (job " << p.job_id << ")";
    if (!r.model.empty()) line << " (model " << r.model << ")";
    if (r.lap_time_s) line << ", lap " << *r.lap_time_s << " s";
    if (r.solve_time_s) line << ", solve " << *r.solve_time_s << " s";
    if (r.sim_lap_time_s) line << ", closed-loop lap " << *r.sim_lap_time_s << " s";
    if (!r.error.empty()) line << " (" << r.error << ")";
    log(line.str());
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace pitwall::regress
