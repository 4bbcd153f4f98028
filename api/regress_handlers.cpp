#include "api/regress_handlers.hpp"

#include "api/json_body.hpp"
#include "api/pagination.hpp"
#include "api/problem.hpp"
#include "api/resource_json.hpp"
#include "storage/regress_store.hpp"

namespace pitwall::api {

namespace {

nlohmann::json runJson(const storage::RegressRun& r) {
  return {{"id", r.id},
          {"suite", r.suite},
          {"solver_version", r.solver_version},
          {"passed", r.passed},
          {"created_at", r.created_at},
          {"results", nlohmann::json::parse(r.results, nullptr, false)}};
}

// One case result: the fields the comparison reads, typed; nothing else.
nlohmann::json caseResult(const nlohmann::json& item, std::size_t index) {
  const std::string where = "results[" + std::to_string(index) + "]";
  if (!item.is_object()) throw invalidField(where, "must be an object");
  FieldReader in(item, where);
  nlohmann::json out;
  const auto name = in.string("case", 300);
  if (!name || name->empty()) throw invalidField(where + ".case", "required");
  out["case"] = *name;
  out["status"] = in.string("status", 100).value_or("");
  // The model the case was planned with (null in runs recorded before it was: the paper's).
  const auto model = in.oneOf("model", {"paper", "car"});
  out["model"] = model ? nlohmann::json(*model) : nlohmann::json(nullptr);
  for (const char* key : {"lap_time_s", "solve_time_s", "sim_lap_time_s"}) {
    const auto v = in.number(key, 0.0, 1e6);
    out[key] = v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  }
  // Negative when the line asks for less than the model gives everywhere (never on a real lap).
  const auto excess = in.number("max_path_accel_excess", -10.0, 1e6);
  out["max_path_accel_excess"] = excess ? nlohmann::json(*excess) : nlohmann::json(nullptr);
  const auto iterations = in.integer("iterations", 0, 1000000);
  out["iterations"] = iterations ? nlohmann::json(*iterations) : nlohmann::json(nullptr);
  const auto job = in.integer("job_id", 1, INT64_MAX);
  out["job_id"] = job ? nlohmann::json(*job) : nlohmann::json(nullptr);
  out["error"] = in.string("error", 2000).value_or("");
  in.rejectUnknown();
  return out;
}

}  // namespace

ApiResponse createRegressRun(ServiceContext& ctx, const ApiRequest& request) {
  const nlohmann::json body = parseJsonObject(request.body);
  FieldReader in(body, "");
  storage::RegressRun run;
  run.suite = in.string("suite", 200).value_or("");
  if (run.suite.empty()) throw invalidField("suite", "required");
  run.solver_version = in.string("solver_version", 200).value_or("unknown");
  const auto passed = in.boolean("passed");
  if (!passed) throw invalidField("passed", "required: true or false");
  run.passed = *passed;
  const std::optional<nlohmann::json> items = in.array("results");
  in.rejectUnknown();
  if (!items) throw invalidField("results", "required: an array of case results");
  nlohmann::json results = nlohmann::json::array();
  for (std::size_t i = 0; i < items->size(); ++i) results.push_back(caseResult((*items)[i], i));
  run.results = dumpJson(results);
  const storage::RegressRun stored = storage::RegressStore(ctx.db()).insert(run);
  ApiResponse response;
  response.status = 201;
  response.body = dumpJson(runJson(stored));
  return response;
}

ApiResponse listRegressRuns(ServiceContext& ctx, const ApiRequest& request) {
  const auto suite = request.queryValue("suite");
  if (!suite || suite->empty()) {
    throw ApiError(400, "invalid_parameter", "Invalid query parameter", "suite is required",
                   nlohmann::json{{"parameter", "suite"}});
  }
  const Page page = parsePage(request, 1000);
  nlohmann::json items = nlohmann::json::array();
  for (const auto& r : storage::RegressStore(ctx.db()).list(*suite, page.limit)) {
    items.push_back(runJson(r));
  }
  ApiResponse response;
  response.body = dumpJson({{"items", items}});
  return response;
}

}  // namespace pitwall::api
