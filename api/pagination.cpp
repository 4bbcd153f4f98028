#include "api/pagination.hpp"

#include <string>

#include "api/decimal_id.hpp"
#include "api/problem.hpp"

namespace pitwall::api {

Page parsePage(const ApiRequest& request, int max_limit) {
  Page page;
  if (auto limit = request.queryValue("limit")) {
    const std::optional<std::int64_t> v = parseDecimalId(*limit);
    if (!v || *v > max_limit) {
      throw ApiError(400, "invalid_parameter", "Invalid query parameter",
                     "limit must be an integer from 1 to " + std::to_string(max_limit) + ", got '" +
                         *limit + "'",
                     nlohmann::json{{"parameter", "limit"}});
    }
    page.limit = static_cast<int>(*v);
  }
  if (auto cursor = request.queryValue("cursor")) {
    page.before_id = parseDecimalId(*cursor);
    if (!page.before_id) {
      throw ApiError(
          400, "invalid_parameter", "Invalid query parameter",
          "cursor must be a next_cursor value from a previous page, got '" + *cursor + "'",
          nlohmann::json{{"parameter", "cursor"}});
    }
  }
  return page;
}

nlohmann::json pageJson(nlohmann::json items, const Page& page,
                        std::optional<std::int64_t> last_id) {
  const bool full = static_cast<int>(items.size()) == page.limit;
  return {{"items", std::move(items)},
          {"next_cursor",
           full && last_id ? nlohmann::json(std::to_string(*last_id)) : nlohmann::json(nullptr)}};
}

std::optional<std::int64_t> queryId(const ApiRequest& request, const std::string& key) {
  const std::optional<std::string> text = request.queryValue(key);
  if (!text) return std::nullopt;
  const std::optional<std::int64_t> id = parseDecimalId(*text);
  if (!id) {
    throw ApiError(400, "invalid_parameter", "Invalid query parameter",
                   key + " must be a positive integer id, got '" + *text + "'",
                   nlohmann::json{{"parameter", key}});
  }
  return id;
}

std::optional<std::int64_t> queryInteger(const ApiRequest& request, const std::string& key,
                                         std::int64_t min, std::int64_t max) {
  const std::optional<std::string> text = request.queryValue(key);
  if (!text) return std::nullopt;
  const std::optional<std::int64_t> value = parseDecimalId(*text);
  if (!value || *value < min || *value > max) {
    throw ApiError(400, "invalid_parameter", "Invalid query parameter",
                   key + " must be an integer from " + std::to_string(min) + " to " +
                       std::to_string(max) + ", got '" + *text + "'",
                   nlohmann::json{{"parameter", key}});
  }
  return value;
}

std::int64_t pathId(const ApiRequest& request, const std::string& key) {
  const auto it = request.path_params.find(key);
  const std::optional<std::int64_t> id =
      it == request.path_params.end() ? std::nullopt : parseDecimalId(it->second);
  if (!id) throw notFound("resource", "no such resource: " + request.path);
  return *id;
}

}  // namespace pitwall::api
