#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/api_types.hpp"
#include "api/resource_json.hpp"

namespace pitwall::api {

// ?limit=1..max (default 50) and ?cursor=<opaque> from a previous page's next_cursor.
// Lists are newest first and the cursor is the last id seen, so pages stay stable while
// new items arrive.
struct Page {
  std::optional<std::int64_t> before_id;
  int limit = 50;
};

Page parsePage(const ApiRequest& request, int max_limit);
// {"items": items, "next_cursor": id or null}
nlohmann::json pageJson(nlohmann::json items, const Page& page,
                        std::optional<std::int64_t> last_id);

// A list response: every record through `to_json`, the cursor from the last record's id.
template <typename Record, typename ToJson>
ApiResponse pageResponse(const std::vector<Record>& records, const Page& page, ToJson to_json) {
  nlohmann::json items = nlohmann::json::array();
  for (const Record& r : records) items.push_back(to_json(r));
  ApiResponse response;
  response.body = dumpJson(
      pageJson(std::move(items), page,
               records.empty() ? std::nullopt : std::optional<std::int64_t>(records.back().id)));
  return response;
}

// ?key=<positive integer>, ApiError naming the parameter otherwise.
std::optional<std::int64_t> queryId(const ApiRequest& request, const std::string& key);
// ?key=<integer in [min, max]>, ApiError naming the parameter and the range otherwise.
std::optional<std::int64_t> queryInteger(const ApiRequest& request, const std::string& key,
                                         std::int64_t min, std::int64_t max);
// The {id} path parameter.
std::int64_t pathId(const ApiRequest& request, const std::string& key = "id");

}  // namespace pitwall::api
