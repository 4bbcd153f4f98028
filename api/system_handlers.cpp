#include <sstream>

#include <nlohmann/json.hpp>

#include "api/problem.hpp"
#include "api/resource_json.hpp"
#include "api/routes.hpp"
#include "storage/job_store.hpp"
#include "storage/migrations.hpp"

namespace pitwall::api {

ApiResponse health(ServiceContext& ctx, const ApiRequest&) {
  const int schema_version = ctx.db().schemaVersion();
  ApiResponse response;
  response.body = dumpJson({{"status", "ok"},
                            {"schema_version", schema_version},
                            {"workers", ctx.workerCount()},
                            {"running", ctx.runningWorkers().load()}});
  return response;
}

ApiResponse metrics(ServiceContext& ctx, const ApiRequest&) {
  storage::Database& db = ctx.db();
  std::ostringstream out;
  const auto counts = storage::JobStore(db).countByState();
  out << "# HELP pitwall_queue_depth Jobs waiting for a worker.\n"
      << "# TYPE pitwall_queue_depth gauge\n"
      << "pitwall_queue_depth " << counts.at("queued") << "\n"
      << "# HELP pitwall_jobs Jobs by state.\n# TYPE pitwall_jobs gauge\n";
  for (const auto& [state, n] : counts)
    out << "pitwall_jobs{state=\"" << state << "\"} " << n << "\n";
  out << "# HELP pitwall_workers Worker processes: configured and running.\n"
      << "# TYPE pitwall_workers gauge\n"
      << "pitwall_workers{kind=\"configured\"} " << ctx.workerCount() << "\n"
      << "pitwall_workers{kind=\"running\"} " << ctx.runningWorkers().load() << "\n"
      << "# HELP pitwall_open_event_streams Open SSE streams.\n"
      << "# TYPE pitwall_open_event_streams gauge\n"
      << "pitwall_open_event_streams " << ctx.streamSlots().openCount() << "\n";
  // Wall time of finished jobs, from the timestamps the database wrote.
  static const double buckets[] = {0.5, 1, 2, 5, 10, 30, 60, 120, 300, 600};
  out << "# HELP pitwall_job_duration_seconds Wall time from start to finish of finished jobs.\n"
      << "# TYPE pitwall_job_duration_seconds histogram\n";
  for (const std::string& type : storage::submittableJobTypes()) {
    const std::vector<double> durations = storage::JobStore(db).finishedDurations(type);
    double sum = 0;
    for (const double d : durations) sum += d;
    for (const double b : buckets) {
      std::size_t n = 0;
      for (const double d : durations) n += d <= b ? 1 : 0;
      out << "pitwall_job_duration_seconds_bucket{type=\"" << type << "\",le=\"" << b << "\"} " << n
          << "\n";
    }
    out << "pitwall_job_duration_seconds_bucket{type=\"" << type << "\",le=\"+Inf\"} "
        << durations.size() << "\n"
        << "pitwall_job_duration_seconds_sum{type=\"" << type << "\"} " << sum << "\n"
        << "pitwall_job_duration_seconds_count{type=\"" << type << "\"} " << durations.size()
        << "\n";
  }
  ApiResponse response;
  response.content_type = "text/plain; version=0.0.4";
  response.body = out.str();
  return response;
}

ApiResponse openapi(ServiceContext&, const ApiRequest&) {
  nlohmann::json paths = nlohmann::json::object();
  const nlohmann::json problem = {
      {"description", "An RFC 9457 problem naming the field, line or parameter at fault"},
      {"content",
       {{"application/problem+json", {{"schema", {{"$ref", "#/components/schemas/Problem"}}}}}}}};
  for (const Route& r : apiRoutes()) {
    std::string method = r.method;
    for (char& c : method) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    nlohmann::json op = {
        {"summary", r.summary},
        {"responses",
         {{r.success_status,
           {{"description", "Success"}, {"content", {{r.success_type, nlohmann::json::object()}}}}},
          {"4XX", problem}}}};
    nlohmann::json params = nlohmann::json::array();
    for (const std::string& p : r.path_params) {
      params.push_back({{"name", p},
                        {"in", "path"},
                        {"required", true},
                        {"schema", {{"type", "integer"}, {"minimum", 1}}}});
    }
    if (!params.empty()) op["parameters"] = params;
    if (r.write) op["security"] = nlohmann::json::array({{{"bearer", nlohmann::json::array()}}});
    paths[r.openapi_path][method] = op;
  }
  const nlohmann::json doc = {
      {"openapi", "3.0.3"},
      {"info",
       {{"title", "Pitwall"},
        {"version", "1"},
        {"description",
         "Race lines (LTO) and closed-loop MPC-Curv simulations. See docs/api.md."}}},
      {"paths", paths},
      {"components",
       {{"securitySchemes", {{"bearer", {{"type", "http"}, {"scheme", "bearer"}}}}},
        {"schemas",
         {{"Problem",
           {{"type", "object"},
            {"properties",
             {{"type", {{"type", "string"}}},
              {"title", {{"type", "string"}}},
              {"status", {{"type", "integer"}}},
              {"detail", {{"type", "string"}}},
              {"instance", {{"type", "string"}}},
              {"field", {{"type", "string"}}},
              {"line", {{"type", "integer"}}}}}}}}}}}};
  ApiResponse response;
  response.body = doc.dump(2);
  return response;
}

}  // namespace pitwall::api
