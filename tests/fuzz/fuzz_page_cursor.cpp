// libFuzzer harness: ?limit= and ?cursor= of the list routes (GET /v1/tracks, /v1/jobs, ...).
// The input is a query string, split at '&' and '=' as the server's map keeps it (first value
// of a key). A page must be refused with a 400 naming the parameter, or hold a limit in
// [1, max] and a positive cursor; the next_cursor a page hands out must parse back to its id.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "api/pagination.hpp"
#include "api/problem.hpp"

namespace {

constexpr int kMaxLimit = 200;  // the server's default --page-limit-max

pitwall::api::ApiRequest requestWithQuery(std::string_view query) {
  pitwall::api::ApiRequest request;
  request.method = "GET";
  request.path = "/v1/jobs";
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    const std::size_t eq = pair.find('=');
    request.query.emplace(std::string(pair.substr(0, eq)),
                          eq == std::string_view::npos ? "" : std::string(pair.substr(eq + 1)));
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return request;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view query(reinterpret_cast<const char*>(data), size);
  try {
    const pitwall::api::Page page = pitwall::api::parsePage(requestWithQuery(query), kMaxLimit);
    if (page.limit < 1 || page.limit > kMaxLimit) std::abort();
    if (page.before_id && *page.before_id <= 0) std::abort();
    // A full page of items hands out the last id as the next cursor; it must lead on.
    const std::int64_t last_id = page.before_id ? *page.before_id : 1;
    const nlohmann::json items(static_cast<std::size_t>(page.limit), nlohmann::json::object());
    const nlohmann::json body = pitwall::api::pageJson(items, page, last_id);
    const std::string next = body.at("next_cursor").get<std::string>();
    const pitwall::api::Page following =
        pitwall::api::parsePage(requestWithQuery("cursor=" + next), kMaxLimit);
    if (following.before_id != last_id) std::abort();
  } catch (const pitwall::api::ApiError& e) {
    if (e.status() != 400 || e.type() != "invalid_parameter") std::abort();
    if (!e.extra().contains("parameter")) std::abort();
  }
  return 0;
}
