#include "clients/cli/event_stream_parser.hpp"

#include <cstdlib>

namespace pitwall::cli {

std::vector<ServerSentEvent> EventStreamParser::feed(std::string_view bytes) {
  std::vector<ServerSentEvent> out;
  buffer_.append(bytes);
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = buffer_.find('\n', start);
    if (end == std::string::npos) break;
    std::string_view text(buffer_.data() + start, end - start);
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    line(text, out);
    start = end + 1;
  }
  buffer_.erase(0, start);
  return out;
}

void EventStreamParser::line(std::string_view text, std::vector<ServerSentEvent>& out) {
  if (text.empty()) {  // blank line: dispatch
    if (has_data_) out.push_back(current_);
    current_ = ServerSentEvent{};
    has_data_ = false;
    return;
  }
  if (text.front() == ':') return;  // comment, e.g. heartbeat
  const std::size_t colon = text.find(':');
  const std::string_view field = text.substr(0, colon);
  std::string_view value =
      colon == std::string_view::npos ? std::string_view() : text.substr(colon + 1);
  if (!value.empty() && value.front() == ' ') value.remove_prefix(1);
  if (field == "data") {
    if (has_data_) current_.data += '\n';
    current_.data.append(value);
    has_data_ = true;
  } else if (field == "event") {
    current_.event = std::string(value);
  } else if (field == "id") {
    char* end = nullptr;
    const std::string v(value);
    const long long id = std::strtoll(v.c_str(), &end, 10);
    if (!v.empty() && *end == '\0') current_.id = id;
  }
}

}  // namespace pitwall::cli
