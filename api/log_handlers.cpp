#include "api/log_handlers.hpp"

#include <algorithm>

#include "api/client_quotas.hpp"
#include "api/pagination.hpp"
#include "api/resource_json.hpp"
#include "api/uploaded_file.hpp"
#include "solver/track/delimited_text.hpp"
#include "storage/content_hash.hpp"
#include "storage/log_store.hpp"

namespace pitwall::api {

namespace {

// What a job needs to know of a log without reading it again.
nlohmann::json logFacts(const DrivenLog& log, const std::string& content) {
  double s_min = log.rows.front().s;
  double s_max = s_min;
  for (const SimLogRow& row : log.rows) {
    s_min = std::min(s_min, row.s);
    s_max = std::max(s_max, row.s);
  }
  // The header: the first line that is neither blank nor a comment (parseDrivenLog found it).
  nlohmann::json columns = nlohmann::json::array();
  std::string_view rest = content;
  while (!rest.empty() && columns.empty()) {
    const std::size_t end = std::min(rest.find('\n'), rest.size());
    for (const DelimitedLine& line : splitDelimitedLines(rest.substr(0, end))) {
      if (line.is_comment) continue;
      for (const auto& field : line.fields) columns.push_back(std::string(field));
    }
    rest.remove_prefix(std::min(end + 1, rest.size()));
  }
  return {{"rows", log.rows.size()},
          {"columns", columns},
          {"time_first_s", log.rows.front().time},
          {"time_last_s", log.rows.back().time},
          {"s_min_m", s_min},
          {"s_max_m", s_max},
          {"has_position", log.has_position}};
}

}  // namespace

ApiError unreadableLog(const DrivenLogError& error) {
  nlohmann::json extra = nlohmann::json::object();
  if (error.line()) extra["line"] = *error.line();
  return ApiError(400, "unreadable_log", "Log unreadable", std::string("log: ") + error.what(),
                  std::move(extra));
}

ApiResponse createLog(ServiceContext& ctx, const ApiRequest& request) {
  UploadedFile upload = readUploadedFile(request, "log", ".csv");
  if (upload.content.size() > ctx.limits().max_body_bytes) {
    throw ApiError(413, "payload_too_large", "Log too large",
                   "the log has " + std::to_string(upload.content.size()) +
                       " bytes, the server takes at most " +
                       std::to_string(ctx.limits().max_body_bytes));
  }
  // A client over its share is refused before its upload is parsed, as tracks are.
  checkStoredBytesQuota(ctx.db(), ctx.limits().quotas, request.client, upload.content.size());
  DrivenLog log;
  try {
    log = parseDrivenLog(upload.content, std::nullopt, kMaxLogRows);
  } catch (const DrivenLogError& e) {
    throw unreadableLog(e);
  }
  storage::LogRecord record;
  record.name = upload.name;
  record.filename = upload.filename;
  record.facts = dumpJson(logFacts(log, upload.content));
  record.source_sha256 = storage::sha256Hex(upload.content);
  record.source = std::move(upload.content);
  record.client = request.client;
  const storage::LogRecord stored = storage::LogStore(ctx.db()).insert(record);
  return createdResponse(logJson(stored), "/v1/logs/" + std::to_string(stored.id));
}

ApiResponse listLogs(ServiceContext& ctx, const ApiRequest& request) {
  const Page page = parsePage(request, ctx.limits().page_limit_max);
  return pageResponse(storage::LogStore(ctx.db()).list(page.before_id, page.limit), page, logJson);
}

ApiResponse getLog(ServiceContext& ctx, const ApiRequest& request) {
  const std::int64_t id = pathId(request);
  const auto log = storage::LogStore(ctx.db()).find(id);
  if (!log) throw notFound("log", "no log with id " + std::to_string(id));
  ApiResponse response;
  response.body = dumpJson(logJson(*log));
  return response;
}

}  // namespace pitwall::api
