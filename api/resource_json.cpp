#include "api/resource_json.hpp"

#include <string>

namespace pitwall::api {

namespace {

nlohmann::json parsedOrNull(const std::optional<std::string>& text) {
  if (!text || text->empty()) return nullptr;
  return nlohmann::json::parse(*text, nullptr, false);
}

template <typename T>
nlohmann::json orNull(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json trackJson(const storage::TrackRecord& t) {
  const std::string self = "/v1/tracks/" + std::to_string(t.id);
  return {{"id", t.id},
          {"name", t.name},
          {"format", t.format},
          {"filename", t.filename},
          {"source_sha256", t.source_sha256},
          {"content_sha256", t.content_sha256 ? nlohmann::json(*t.content_sha256) : nullptr},
          {"created_at", t.created_at},
          {"facts", nlohmann::json::parse(t.facts, nullptr, false)},
          {"links", {{"self", self}, {"raceline", self + "/raceline"}}}};
}

nlohmann::json vehicleJson(const storage::VehicleRecord& v) {
  nlohmann::json links = {{"self", "/v1/vehicles/" + std::to_string(v.id)}};
  nlohmann::json identified = nullptr;
  if (v.job_id) {
    // An identify job's car: where it came from.
    identified = {{"parent_vehicle_id", orNull(v.parent_vehicle_id)},
                  {"log_id", orNull(v.log_id)},
                  {"job_id", *v.job_id}};
    if (v.parent_vehicle_id)
      links["parent"] = "/v1/vehicles/" + std::to_string(*v.parent_vehicle_id);
    if (v.log_id) links["log"] = "/v1/logs/" + std::to_string(*v.log_id);
    links["job"] = "/v1/jobs/" + std::to_string(*v.job_id);
  }
  return {{"id", v.id},
          {"name", v.name},
          {"is_default", v.is_default},
          {"created_at", v.created_at},
          {"params", nlohmann::json::parse(v.params, nullptr, false)},
          {"identified", identified},
          {"links", links}};
}

nlohmann::json logJson(const storage::LogRecord& l) {
  return {{"id", l.id},
          {"name", l.name},
          {"filename", l.filename},
          {"source_sha256", l.source_sha256},
          {"created_at", l.created_at},
          {"facts", nlohmann::json::parse(l.facts, nullptr, false)},
          {"links", {{"self", "/v1/logs/" + std::to_string(l.id)}}}};
}

nlohmann::json jobJson(const storage::JobRecord& j) {
  const std::string self = "/v1/jobs/" + std::to_string(j.id);
  nlohmann::json links = {
      {"self", self}, {"events", self + "/events"}, {"cancel", self + "/cancel"}};
  if (j.type == "lto" || j.type == "identify") links["raceline"] = self + "/raceline";
  if (j.type == "sim") links["log"] = self + "/log";
  if (j.type == "identify") {
    links["residuals"] = self + "/residuals";
    if (j.log_id) links["input_log"] = "/v1/logs/" + std::to_string(*j.log_id);
    if (j.output_vehicle_id) {
      links["identified_vehicle"] = "/v1/vehicles/" + std::to_string(*j.output_vehicle_id);
    }
  }
  links["result"] = self + "/result";
  if (j.parent_job_id) links["sweep"] = "/v1/jobs/" + std::to_string(*j.parent_job_id);
  nlohmann::json result = parsedOrNull(j.result);
  // The identified car's id is known once the outcome is stored with it (JobStore::finish).
  if (j.type == "identify" && result.is_object()) {
    result["identified_vehicle_id"] = orNull(j.output_vehicle_id);
  }
  nlohmann::json body = {{"id", j.id},
                         {"type", j.type},
                         {"state", j.state},
                         {"track_id", j.track_id},
                         {"vehicle_id", j.vehicle_id},
                         {"lto_job_id", orNull(j.lto_job_id)},
                         {"parent_job_id", orNull(j.parent_job_id)},
                         {"options", nlohmann::json::parse(j.options, nullptr, false)},
                         {"attempts", j.attempts},
                         {"max_attempts", j.max_attempts},
                         {"worker_pid", orNull(j.worker_pid)},
                         {"worker_node", orNull(j.worker_node)},
                         {"cancel_requested", j.cancel_requested},
                         {"progress", j.progress},
                         {"error", orNull(j.error)},
                         {"result", result},
                         {"created_at", j.created_at},
                         {"started_at", orNull(j.started_at)},
                         {"finished_at", orNull(j.finished_at)},
                         {"links", links}};
  if (j.type == "identify") {
    body["log_id"] = orNull(j.log_id);
    body["identified_vehicle_id"] = orNull(j.output_vehicle_id);
  }
  return body;
}

ApiResponse createdResponse(const nlohmann::json& body, const std::string& location) {
  ApiResponse response;
  response.status = 201;
  response.body = dumpJson(body);
  response.headers.emplace_back("Location", location);
  return response;
}

std::string dumpJson(const nlohmann::json& value) {
  return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace pitwall::api
