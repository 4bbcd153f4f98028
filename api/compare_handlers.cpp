#include "api/compare_handlers.hpp"

#include <map>
#include <stdexcept>

#include "api/comparison_json.hpp"
#include "api/job_laps.hpp"
#include "api/lap_context.hpp"
#include "api/pagination.hpp"
#include "api/problem.hpp"
#include "api/resource_json.hpp"
#include "storage/job_store.hpp"
#include "storage/vehicle_store.hpp"

namespace pitwall::api {

namespace {

using nlohmann::json;

std::int64_t requiredJob(const ApiRequest& request, const std::string& parameter) {
  const std::optional<std::int64_t> id = queryId(request, parameter);
  if (!id) {
    throw ApiError(400, "invalid_parameter", "Invalid query parameter",
                   parameter + " is required: the id of an LTO or sim job to compare",
                   json{{"parameter", parameter}});
  }
  return *id;
}

json parsedOr(const std::string& text, json fallback) {
  const json parsed = json::parse(text, nullptr, false);
  return parsed.is_discarded() ? fallback : parsed;
}

json describe(const JobLaps& laps, std::size_t lap, const json& vehicle) {
  const storage::JobRecord& job = *laps.job;
  json d = {{"job_id", job.id},
            {"type", job.type},
            {"lap", laps.laps[lap].number},
            {"vehicle_id", job.vehicle_id},
            {"vehicle", vehicle.value("name", "")},
            {"options", parsedOr(job.options, json::object())}};
  if (job.lto_job_id) d["lto_job_id"] = *job.lto_job_id;
  if (laps.result.is_object()) {
    for (const char* key : {"scheme", "nodes", "solver_version", "plant"}) {
      if (laps.result.contains(key)) d[key] = laps.result.at(key);
    }
  }
  return d;
}

// Every leaf of a JSON object by its dotted path.
void flatten(const json& value, const std::string& prefix, std::map<std::string, json>& out) {
  if (value.is_object() && !value.empty()) {
    for (auto it = value.begin(); it != value.end(); ++it) {
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
    }
    return;
  }
  out[prefix] = value;
}

// What differs between the two sides besides the laps: the job type, every job option (of two
// jobs of one type) and every vehicle parameter, so a changed parameter is named, not only the
// ids.
json differences(const json& a, const json& b, const json& vehicle_a, const json& vehicle_b) {
  std::map<std::string, json> left, right;
  if (a.at("type") != b.at("type")) {
    left["type"] = a.at("type");
    right["type"] = b.at("type");
  } else {
    flatten(a.at("options"), "options", left);
    flatten(b.at("options"), "options", right);
  }
  flatten(vehicle_a, "vehicle", left);
  flatten(vehicle_b, "vehicle", right);
  for (const char* key : {"solver_version", "plant"}) {
    if (a.contains(key) && b.contains(key)) {
      left[key] = a.at(key);
      right[key] = b.at(key);
    }
  }
  json out = json::array();
  for (const auto& [name, value] : left) {
    const auto other = right.find(name);
    const json b_value = other == right.end() ? json() : other->second;
    if (value != b_value) out.push_back({{"name", name}, {"a", value}, {"b", b_value}});
  }
  for (const auto& [name, value] : right) {
    if (!left.count(name)) out.push_back({{"name", name}, {"a", json()}, {"b", value}});
  }
  return out;
}

json vehicleDocument(ServiceContext& ctx, std::int64_t id) {
  const auto record = storage::VehicleStore(ctx.db()).find(id);
  return record ? parsedOr(record->params, json::object()) : json::object();
}

}  // namespace

ApiResponse compareJobs(ServiceContext& ctx, const ApiRequest& request) {
  const int samples = static_cast<int>(queryInteger(request, "samples", 10, 5000).value_or(500));
  const std::int64_t id_a = requiredJob(request, "a");
  const std::int64_t id_b = requiredJob(request, "b");
  storage::JobStore jobs(ctx.db());
  const JobLaps a = lapsOfJob(jobs, id_a, "a");
  const JobLaps b = lapsOfJob(jobs, id_b, "b");
  if (a.track_id != b.track_id) {
    throw ApiError(422, "different_tracks", "Laps of different tracks",
                   "job " + std::to_string(id_a) + " is on track " + std::to_string(a.track_id) +
                       ", job " + std::to_string(id_b) + " on track " + std::to_string(b.track_id) +
                       "; compare two laps of one track",
                   json{{"parameter", "b"}, {"track_a", a.track_id}, {"track_b", b.track_id}});
  }
  const std::size_t lap_a = chosenLap(a, queryInteger(request, "lap_a", 1, 1000), "lap_a", true);
  const std::size_t lap_b = chosenLap(b, queryInteger(request, "lap_b", 1, 1000), "lap_b", true);
  // One set of sectors for both sides: A's plan's, with A's car.
  const VehicleParams vehicle = storedVehicle(ctx, a.vehicle_id);
  const SectorChoice sectors = requestedSectors(ctx, request, a, vehicle);
  const double length = a.track_length_m;
  try {
    ComparisonGrid grid;
    grid.samples = samples;
    grid.sectors = sectors.sectors;
    const RaceLineComparison comparison = compareRaceLines(
        a.laps[lap_a].profile(length), b.laps[lap_b].profile(length), length, grid);
    const json vehicle_a = vehicleDocument(ctx, a.vehicle_id);
    const json vehicle_b = vehicleDocument(ctx, b.vehicle_id);
    const json side_a = describe(a, lap_a, vehicle_a);
    const json side_b = describe(b, lap_b, vehicle_b);
    json body = comparisonJson(comparison, side_a, side_b);
    body["track_id"] = a.track_id;
    body["sector_count"] = sectors.sectors.size();
    body["sector_source"] = sectors.source;
    body["differences"] = differences(side_a, side_b, vehicle_a, vehicle_b);
    ApiResponse response;
    response.body = dumpJson(body);
    return response;
  } catch (const std::invalid_argument& e) {
    // Stored race lines and logs are the server's own output: one that does not compare is its
    // fault.
    throw ApiError(500, "stored_result_unreadable", "Stored lap unreadable",
                   std::string("comparing jobs ") + std::to_string(id_a) + " and " +
                       std::to_string(id_b) + ": " + e.what());
  }
}

}  // namespace pitwall::api
