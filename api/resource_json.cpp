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
  return {{"id", v.id},
          {"name", v.name},
          {"is_default", v.is_default},
          {"created_at", v.created_at},
          {"params", nlohmann::json::parse(v.params, nullptr, false)},
          {"links", {{"self", "/v1/vehicles/" + std::to_string(v.id)}}}};
}

nlohmann::json jobJson(const storage::JobRecord& j) {
  const std::string self = "/v1/jobs/" + std::to_string(j.id);
  nlohmann::json links = {
      {"self", self}, {"events", self + "/events"}, {"cancel", self + "/cancel"}};
  if (j.type == "lto") links["raceline"] = self + "/raceline";
  if (j.type == "sim") links["log"] = self + "/log";
  links["result"] = self + "/result";
  if (j.parent_job_id) links["sweep"] = "/v1/jobs/" + std::to_string(*j.parent_job_id);
  return {{"id", j.id},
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
          {"result", parsedOrNull(j.result)},
          {"created_at", j.created_at},
          {"started_at", orNull(j.started_at)},
          {"finished_at", orNull(j.finished_at)},
          {"links", links}};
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
