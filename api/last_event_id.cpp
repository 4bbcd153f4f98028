#include "api/last_event_id.hpp"

#include "api/decimal_id.hpp"
#include "api/problem.hpp"

namespace pitwall::api {

std::int64_t parseLastEventId(const std::string& text) {
  if (text.empty()) return 0;
  if (const auto id = parseDecimalId(text, /*allow_zero=*/true)) return *id;
  // The echo is cut: the header can be as long as the library lets a header be.
  throw ApiError(400, "invalid_header", "Invalid Last-Event-ID",
                 "Last-Event-ID must be an event id (a non-negative integer of at most 18 "
                 "digits), got '" +
                     text.substr(0, 40) + (text.size() > 40 ? "...'" : "'"),
                 nlohmann::json{{"header", "Last-Event-ID"}});
}

}  // namespace pitwall::api
