#include "api/job_handlers.hpp"

#include <algorithm>
#include <cstdio>

#include "api/client_quotas.hpp"
#include "api/frontier_options.hpp"
#include "api/job_option_table.hpp"
#include "api/job_options.hpp"
#include "api/json_body.hpp"
#include "api/log_handlers.hpp"
#include "api/pagination.hpp"
#include "api/problem.hpp"
#include "api/resource_json.hpp"
#include "api/stored_track_summary.hpp"
#include "api/sweep_options.hpp"
#include "solver/vehicle/corridor.hpp"
#include "solver/vehicle/vehicle_json.hpp"
#include "storage/content_hash.hpp"
#include "storage/job_store.hpp"
#include "storage/log_store.hpp"
#include "storage/track_store.hpp"
#include "storage/vehicle_store.hpp"

namespace pitwall::api {

namespace {

ApiError unknownReference(const std::string& field, std::int64_t id) {
  return ApiError(422, "unknown_reference", "Unknown reference",
                  field + ": no such id " + std::to_string(id), nlohmann::json{{"field", field}});
}

// The car must fit between the edges: found now, not by a worker minutes later, and from the
// stored facts (the narrowest width, min of N_L + N_R over the nodes, and where it is), never by
// building the track in this thread: a 100 000-point track took 5.5 s and 400 MB here.
void checkFits(ServiceContext& ctx, const storage::TrackRecord& track,
               const storage::VehicleRecord& vehicle) {
  // The corridor the LTO and the MPC keep: the car and its edge margin on either side.
  const double corridor_width =
      corridorWidth(corridorOf(vehicleFromJson(nlohmann::json::parse(vehicle.params))));
  nlohmann::json facts = nlohmann::json::parse(track.facts, nullptr, false);
  const auto fits = [&] {
    return facts.is_object() && facts.contains("min_width_m") && facts["min_width_m"].is_number() &&
           facts["min_width_m"].get<double>() >= corridor_width;
  };
  if (fits()) return;
  if (!facts.is_object() || !facts.contains("narrowest")) {
    facts = completeTrackSummary(ctx, track, false).facts;  // stored before the facts had it
    if (fits()) return;
  }
  const nlohmann::json& at = facts.at("narrowest");
  char text[240];
  std::snprintf(text, sizeof text,
                "at s = %.2f m (%.2f, %.2f) the track is %.2f m wide (its narrowest point), "
                "narrower than the car with its edge margins (%.2f m)",
                at.at("s_m").get<double>(), at.at("x_m").get<double>(), at.at("y_m").get<double>(),
                at.at("width_m").get<double>(), corridor_width);
  throw ApiError(
      422, "track_too_narrow", "Track too narrow for the car", text,
      nlohmann::json{{"code", "too_narrow"}, {"field", "vehicle_id"}, {"index", at.at("node")}});
}

// The log must exist and be one of this track: every s in [0, length). Found from the stored
// facts; only a log that fails reads its rows again, to name the first row off the track.
void checkLogFitsTrack(storage::Database& db, std::int64_t log_id,
                       const storage::TrackRecord& track) {
  const auto log = storage::LogStore(db).find(log_id);
  if (!log) throw unknownReference("log_id", log_id);
  const nlohmann::json facts = nlohmann::json::parse(log->facts, nullptr, false);
  const nlohmann::json track_facts = nlohmann::json::parse(track.facts, nullptr, false);
  if (!track_facts.is_object() || !track_facts.value("length_m", nlohmann::json()).is_number()) {
    return;  // the worker checks it against the track it builds
  }
  const double length = track_facts["length_m"].get<double>();
  // Logs stored before s_min_m was a fact take the slow path below.
  if (facts.is_object() && facts.value("s_max_m", nlohmann::json()).is_number() &&
      facts.value("s_min_m", nlohmann::json()).is_number() &&
      facts["s_min_m"].get<double>() >= 0.0 && facts["s_max_m"].get<double>() < length) {
    return;
  }
  const auto stored = storage::LogStore(db).findWithSource(log_id);
  try {
    parseDrivenLog(stored->source, length, kMaxLogRows);
  } catch (const DrivenLogError& e) {
    nlohmann::json extra = {{"field", "log_id"}};
    if (e.line()) extra["line"] = *e.line();
    throw ApiError(422, "log_not_of_track", "Log not of this track",
                   "log_id: log " + std::to_string(log_id) + " does not fit track " +
                       std::to_string(track.id) + ": " + e.what(),
                   std::move(extra));
  }
}

// The track's shortest path between its edges (a stored fact), against which a frontier's least
// budget is checked; facts stored before it existed are made once more.
std::optional<double> shortestPathOf(ServiceContext& ctx, const storage::TrackRecord& track) {
  nlohmann::json facts = nlohmann::json::parse(track.facts, nullptr, false);
  if (!facts.is_object() || !facts.contains("shortest_path_m")) {
    facts = completeTrackSummary(ctx, track, false).facts;
  }
  const nlohmann::json path = facts.value("shortest_path_m", nlohmann::json());
  return path.is_number() ? std::optional(path.get<double>()) : std::nullopt;
}

ApiResponse jobResponse(int status, const storage::JobRecord& job) {
  ApiResponse response;
  response.status = status;
  response.body = dumpJson(jobJson(job));
  response.headers.emplace_back("Location", "/v1/jobs/" + std::to_string(job.id));
  return response;
}

}  // namespace

ApiResponse createJob(ServiceContext& ctx, const ApiRequest& request) {
  const nlohmann::json body = parseJsonObject(request.body);
  FieldReader in(body, "");
  const std::string type = in.oneOf("type", storage::submittableJobTypes()).value_or("");
  if (type.empty())
    throw invalidField("type",
                       "required: one of " + commaSeparated(storage::submittableJobTypes()));
  std::optional<std::int64_t> track_id = in.integer("track_id", 1, INT64_MAX);
  std::optional<std::int64_t> vehicle_id = in.integer("vehicle_id", 1, INT64_MAX);
  const std::optional<std::int64_t> lto_job_id = in.integer("lto_job_id", 1, INT64_MAX);
  const std::optional<std::int64_t> log_id = in.integer("log_id", 1, INT64_MAX);
  const nlohmann::json raw_options = in.object("options").value_or(nlohmann::json::object());
  in.rejectUnknown();

  storage::Database& db = ctx.db();
  storage::JobStore jobs(db);
  storage::NewJob job;
  job.type = type;
  if (log_id && type != "identify") throw invalidField("log_id", "only for identify jobs");
  if (type == "sim") {
    if (!lto_job_id)
      throw invalidField("lto_job_id",
                         "required for a sim job: the LTO job whose race line it follows");
    const auto lto = jobs.find(*lto_job_id);
    if (!lto || lto->type != "lto") throw unknownReference("lto_job_id", *lto_job_id);
    if (lto->state != storage::JobState::Succeeded) {
      throw ApiError(409, "lto_not_succeeded", "LTO job has no race line",
                     "lto_job_id: job " + std::to_string(lto->id) + " is " + toString(lto->state) +
                         "; a sim job needs a succeeded LTO job",
                     nlohmann::json{{"field", "lto_job_id"}, {"state", lto->state}});
    }
    if (track_id && *track_id != lto->track_id) {
      throw invalidField("track_id", "differs from the LTO job's track " +
                                         std::to_string(lto->track_id) + "; omit it");
    }
    track_id = lto->track_id;
    if (!vehicle_id) vehicle_id = lto->vehicle_id;
    job.lto_job_id = lto->id;
    const nlohmann::json sim_options =
        normalizeSimOptions(simOptionsOnLine(raw_options, nlohmann::json::parse(lto->options)));
    if (!sim_options.at("plant_vehicle_id").is_null()) {
      const std::int64_t id = sim_options.at("plant_vehicle_id").get<std::int64_t>();
      if (!storage::VehicleStore(db).find(id)) {
        throw unknownReference("options.plant_vehicle_id", id);
      }
    }
    job.options = dumpJson(sim_options);
  } else {
    if (lto_job_id) throw invalidField("lto_job_id", "only for sim jobs");
    if (!track_id) throw invalidField("track_id", "required");
    if (type == "lto")
      job.options = dumpJson(normalizeLtoOptions(raw_options, ctx.limits().worker));
    if (type == "identify") {
      if (!log_id) {
        throw invalidField("log_id",
                           "required for an identify job: the log (POST /v1/logs) "
                           "of the lap the car is identified from");
      }
      job.log_id = *log_id;
      // The identified car's LTO runs with this server's bounds (the CPU limit under the job
      // time limit), fixed here as an LTO job's are.
      nlohmann::json options = normalizeJobOptions("identify", raw_options, ctx.limits().worker);
      options["lto"] = normalizeLtoOptions({{"model", options.at("model")}}, ctx.limits().worker);
      job.options = dumpJson(options);
    }
  }
  if (!vehicle_id) vehicle_id = ctx.defaultVehicleId();
  const auto track = storage::TrackStore(db).find(*track_id);
  if (!track) throw unknownReference("track_id", *track_id);
  const auto vehicle = storage::VehicleStore(db).find(*vehicle_id);
  if (!vehicle) throw unknownReference("vehicle_id", *vehicle_id);
  if (storage::isSweepType(type)) {
    // The parameters' ranges are the job's car's: known only now.
    const VehicleParams car = vehicleFromJson(nlohmann::json::parse(vehicle->params));
    const nlohmann::json sweep =
        type == "frontier" ? normalizeFrontierOptions(raw_options, car, ctx.limits().worker,
                                                      shortestPathOf(ctx, *track))
                           : normalizeSweepOptions(raw_options, car, ctx.limits().worker);
    job.options = dumpJson(sweep);
    const SweepSpec spec = sweepSpecFromJson(sweep);
    for (const std::vector<int>& chain : sweepChains(spec.sizes())) {
      job.part_options.push_back(dumpJson({{"points", chain}}));
    }
  }
  checkFits(ctx, *track, *vehicle);
  if (type == "identify") checkLogFitsTrack(db, *job.log_id, *track);
  if (type == "lto" || storage::isSweepType(type) || type == "identify") {
    // An identify job solves the identified car's LTO on the default grid of its model.
    const nlohmann::json stored = nlohmann::json::parse(job.options);
    const nlohmann::json& lto_options = type == "identify" ? stored.at("lto") : stored;
    const nlohmann::json facts = nlohmann::json::parse(track->facts, nullptr, false);
    if (facts.is_object() && facts.value("length_m", nlohmann::json()).is_number() &&
        facts.value("max_abs_curvature_per_m", nlohmann::json()).is_number()) {
      checkLtoGridFits(lto_options, facts["length_m"].get<double>(),
                       facts["max_abs_curvature_per_m"].get<double>(), ctx.limits().worker);
    }
  }

  job.track_id = *track_id;
  job.vehicle_id = *vehicle_id;
  job.max_attempts = ctx.limits().default_max_attempts;
  job.client = request.client;
  job.max_queued = ctx.limits().quotas.max_queued_jobs;
  job.idempotency_key = request.header("idempotency-key");
  if (job.idempotency_key && (job.idempotency_key->empty() || job.idempotency_key->size() > 200)) {
    throw badRequest("invalid_header", "Idempotency-Key must be 1 to 200 characters",
                     nlohmann::json{{"header", "Idempotency-Key"}});
  }
  // Keys are scoped per credential: one token's client can neither replay nor block another's
  // job by guessing its key. Stored as "<sha256 of Authorization>:<key>".
  if (job.idempotency_key) {
    const auto authorization = request.header("authorization");
    if (authorization) {
      job.idempotency_key = storage::sha256Hex(*authorization) + ":" + *job.idempotency_key;
    }
  }
  // The fingerprint covers what the job will do, so equal requests written differently
  // (key order, defaults spelled out) are the same request.
  job.request_sha256 = storage::sha256Hex(
      dumpJson({{"type", job.type},
                {"track_id", job.track_id},
                {"vehicle_id", job.vehicle_id},
                {"lto_job_id", job.lto_job_id ? nlohmann::json(*job.lto_job_id) : nullptr},
                {"log_id", job.log_id ? nlohmann::json(*job.log_id) : nullptr},
                {"options", nlohmann::json::parse(job.options)}}));
  try {
    const auto [record, created] = jobs.create(job);
    if (created) ctx.jobQueued();
    ApiResponse response = jobResponse(created ? 202 : 200, record);
    if (!created) response.headers.emplace_back("Idempotent-Replayed", "true");
    return response;
  } catch (const storage::QueueQuotaExceeded& e) {
    const std::string sweep_share =
        job.part_options.empty()
            ? ""
            : " (this sweep would queue " + std::to_string(1 + job.part_options.size()) +
                  ": itself and " + std::to_string(job.part_options.size()) + " parts of at most " +
                  std::to_string(kMaxPointsPerChain) + " points)";
    throw quotaExceeded("queued_jobs", e.limit(),
                        "this client has " + std::to_string(e.queued()) +
                            " jobs waiting for a worker, its quota is " +
                            std::to_string(e.limit()) + " (the server's --max-queued-jobs)" +
                            sweep_share + "; submit more once some have started",
                        30);
  } catch (const storage::IdempotencyConflict& e) {
    throw ApiError(422, "idempotency_key_reused", "Idempotency-Key reused",
                   "Idempotency-Key was already used for job " + std::to_string(e.jobId()) +
                       " with a different request; use a new key",
                   nlohmann::json{{"header", "Idempotency-Key"}, {"job_id", e.jobId()}});
  }
}

ApiResponse listJobs(ServiceContext& ctx, const ApiRequest& request) {
  const Page page = parsePage(request, ctx.limits().page_limit_max);
  storage::JobFilter filter;
  if (auto state = request.queryValue("state")) {
    filter.state = storage::parseJobState(*state);
    if (!filter.state) {
      throw ApiError(
          400, "invalid_parameter", "Invalid query parameter",
          "state must be queued, running, succeeded, failed or cancelled, got '" + *state + "'",
          nlohmann::json{{"parameter", "state"}});
    }
  }
  if (auto type = request.queryValue("type")) {
    const std::vector<std::string>& types = storage::storedJobTypes();
    if (std::find(types.begin(), types.end(), *type) == types.end()) {
      throw ApiError(400, "invalid_parameter", "Invalid query parameter",
                     "type must be one of " + commaSeparated(types) + ", got '" + *type + "'",
                     nlohmann::json{{"parameter", "type"}});
    }
    filter.type = *type;
  }
  filter.track_id = queryId(request, "track_id");
  filter.vehicle_id = queryId(request, "vehicle_id");
  const auto jobs = storage::JobStore(ctx.db()).list(filter, page.before_id, page.limit);
  return pageResponse(jobs, page, jobJson);
}

ApiResponse getJob(ServiceContext& ctx, const ApiRequest& request) {
  const std::int64_t id = pathId(request);
  const auto job = storage::JobStore(ctx.db()).find(id);
  if (!job) throw notFound("job", "no job with id " + std::to_string(id));
  ApiResponse response;
  response.body = dumpJson(jobJson(*job));
  return response;
}

ApiResponse cancelJob(ServiceContext& ctx, const ApiRequest& request) {
  const std::int64_t id = pathId(request);
  storage::JobStore jobs(ctx.db());
  const auto before = jobs.find(id);
  if (!before) throw notFound("job", "no job with id " + std::to_string(id));
  if (before->terminal()) {
    throw ApiError(
        409, "job_finished", "Job already finished",
        "job " + std::to_string(id) + " is " + toString(before->state) + "; nothing to cancel",
        nlohmann::json{{"state", before->state}});
  }
  const auto after = jobs.requestCancel(id);
  ctx.jobQueued();  // wakes the supervisor, which stops a running worker
  return jobResponse(after->state == storage::JobState::Cancelled ? 200 : 202, *after);
}

ApiResponse jobOptionDefaults(ServiceContext& ctx, const ApiRequest&) {
  // The validators themselves, given nothing: the defaults cannot drift from what a job stores.
  // The fields are the option table itself, from which clients build their forms.
  const WorkerBounds& bounds = ctx.limits().worker;
  ApiResponse response;
  response.body =
      dumpJson({{"lto", normalizeLtoOptions(nlohmann::json::object(), bounds)},
                {"sim", normalizeSimOptions(nlohmann::json::object())},
                {"identify", normalizeJobOptions("identify", nlohmann::json::object(), bounds)},
                {"fields",
                 {{"lto", jobOptionFieldsJson("lto", bounds)},
                  {"sim", jobOptionFieldsJson("sim", bounds)},
                  {"identify", jobOptionFieldsJson("identify", bounds)}}}});
  return response;
}

ApiResponse listLapTimes(ServiceContext& ctx, const ApiRequest& request) {
  const Page page = parsePage(request, 10000);
  const auto rows = storage::JobStore(ctx.db()).lapTimes(
      queryId(request, "track_id"), queryId(request, "vehicle_id"), page.limit);
  nlohmann::json items = nlohmann::json::array();
  for (const auto& r : rows) {
    items.push_back({{"job_id", r.job_id},
                     {"type", r.type},
                     {"track_id", r.track_id},
                     {"vehicle_id", r.vehicle_id},
                     {"lap", r.lap},
                     {"lap_time_s", r.lap_time_s},
                     {"finished_at", r.finished_at}});
  }
  ApiResponse response;
  response.body = dumpJson({{"items", items}});
  return response;
}

}  // namespace pitwall::api
