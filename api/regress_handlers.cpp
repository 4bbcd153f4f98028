#include "api/regress_handlers.hpp"

#include "api/client_quotas.hpp"
#include "api/json_body.hpp"
#include "api/pagination.hpp"
#include "api/problem.hpp"
#include "api/resource_json.hpp"
#include "storage/regress_store.hpp"

namespace pitwall::api {

namespace {

// A suite of every track we have is 48 cases; 1000 leaves room and bounds the stored row at
// about 2.5 MB (1000 cases of at most 300 + 100 + 2000 characters of text and 6 numbers).
constexpr std::size_t kMaxRegressCases = 1000;
// What one GET page carries of stored results: stored rows are never parsed to be listed, their
// text is copied into the answer, so this bounds the memory of a listing.
constexpr std::int64_t kRegressPageBytes = 4 << 20;

// The run without its results as JSON text, then the stored results array spliced in as the
// stored text (appended to `out`): the rows were written by this server, and parsing 1000 rows to
// print them again held 205 MB for one 12.5 MB row.
void appendRunJson(std::string& out, const storage::RegressRun& r) {
  std::string head = dumpJson({{"id", r.id},
                               {"suite", r.suite},
                               {"solver_version", r.solver_version},
                               {"passed", r.passed},
                               {"created_at", r.created_at},
                               {"results_omitted", r.results_omitted}});
  head.pop_back();  // the closing brace
  out += head;
  out += ",\"results\":";
  out += r.results_omitted || r.results.empty() ? "null" : r.results;
  out += "}";
}

// One case result: the fields the comparison reads, typed, and only those given, so a stored
// row is never larger than its request (a bare {"case":"a"} used to become nine keys).
nlohmann::json caseResult(const nlohmann::json& item, std::size_t index) {
  const std::string where = "results[" + std::to_string(index) + "]";
  if (!item.is_object()) throw invalidField(where, "must be an object");
  FieldReader in(item, where);
  nlohmann::json out;
  const auto name = in.string("case", 300);
  if (!name || name->empty()) throw invalidField(where + ".case", "required");
  out["case"] = *name;
  if (const auto status = in.string("status", 100)) out["status"] = *status;
  // The model the case was planned with (absent in runs recorded before it was: the paper's).
  if (const auto model = in.oneOf("model", {"paper", "car"})) out["model"] = *model;
  for (const char* key : {"lap_time_s", "solve_time_s", "sim_lap_time_s"}) {
    if (const auto v = in.number(key, 0.0, 1e6)) out[key] = *v;
  }
  // Negative when the line asks for less than the model gives everywhere (never on a real lap).
  if (const auto excess = in.number("max_path_accel_excess", -10.0, 1e6)) {
    out["max_path_accel_excess"] = *excess;
  }
  if (const auto iterations = in.integer("iterations", 0, 1000000)) out["iterations"] = *iterations;
  if (const auto job = in.integer("job_id", 1, INT64_MAX)) out["job_id"] = *job;
  if (const auto error = in.string("error", 2000)) out["error"] = *error;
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
  if (items->size() > kMaxRegressCases) {
    throw ApiError(413, "too_many_items", "Too many items",
                   "results has " + std::to_string(items->size()) +
                       " cases; a run records at most " + std::to_string(kMaxRegressCases),
                   nlohmann::json{{"field", "results"}, {"max_items", kMaxRegressCases}});
  }
  nlohmann::json results = nlohmann::json::array();
  for (std::size_t i = 0; i < items->size(); ++i) results.push_back(caseResult((*items)[i], i));
  run.results = dumpJson(results);
  run.client = request.client;
  checkStoredBytesQuota(ctx.db(), ctx.limits().quotas, request.client,
                        run.results.size() + run.suite.size() + run.solver_version.size());
  const storage::RegressRun stored = storage::RegressStore(ctx.db()).insert(run);
  ApiResponse response;
  response.status = 201;
  appendRunJson(response.body, stored);
  return response;
}

ApiResponse listRegressRuns(ServiceContext& ctx, const ApiRequest& request) {
  const auto suite = request.queryValue("suite");
  if (!suite || suite->empty()) {
    throw ApiError(400, "invalid_parameter", "Invalid query parameter", "suite is required",
                   nlohmann::json{{"parameter", "suite"}});
  }
  const Page page = parsePage(request, 1000);
  storage::RegressPage runs = storage::RegressStore(ctx.db()).listPage(
      *suite, page.before_id, page.limit, kRegressPageBytes);
  std::size_t bytes = 64;
  for (const storage::RegressRun& r : runs.runs) bytes += r.results.size() + 300;
  std::string body;
  body.reserve(bytes);  // one allocation for the page, not a doubling string
  body = "{\"items\":[";
  for (std::size_t i = 0; i < runs.runs.size(); ++i) {
    if (i > 0) body += ",";
    appendRunJson(body, runs.runs[i]);
    std::string().swap(runs.runs[i].results);  // copied into the page: freed as it goes
  }
  body += "],\"next_cursor\":";
  body += runs.more && !runs.runs.empty() ? "\"" + std::to_string(runs.runs.back().id) + "\""
                                          : std::string("null");
  body += "}";
  ApiResponse response;
  response.body = std::move(body);
  return response;
}

}  // namespace pitwall::api
