// libFuzzer harness: the Last-Event-ID header (and ?last_event_id=) of GET /v1/jobs/{id}/events.
// A value must be refused with a 400 or accepted as exactly the decimal number it spells: an
// accepted value that is not its own digits (a sign, spaces, an overflow clamped to INT64_MAX)
// would resume the stream somewhere the client did not ask for.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "api/last_event_id.hpp"
#include "api/problem.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const std::int64_t after = pitwall::api::parseLastEventId(text);
    if (after < 0) std::abort();
    if (text.empty()) {
      if (after != 0) std::abort();
      return 0;
    }
    const std::size_t first = text.find_first_not_of('0');
    const std::string digits = first == std::string::npos ? "0" : text.substr(first);
    if (std::to_string(after) != digits) std::abort();
  } catch (const pitwall::api::ApiError& e) {
    if (e.status() != 400 || e.type() != "invalid_header") std::abort();
    // The detail echoes the value, cut: a 16 KB header must not become a 16 KB answer.
    if (std::string(e.what()).size() > 200) std::abort();
  }
  return 0;
}
