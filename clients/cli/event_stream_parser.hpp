#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pitwall::cli {

struct ServerSentEvent {
  std::optional<std::int64_t> id;
  std::string event = "message";
  std::string data;
};

// Incremental text/event-stream parser (the WHATWG rules the server needs: id, event, data,
// comments, LF or CRLF line ends, events split across network reads).
class EventStreamParser {
 public:
  std::vector<ServerSentEvent> feed(std::string_view bytes);

 private:
  void line(std::string_view text, std::vector<ServerSentEvent>& out);
  std::string buffer_;
  ServerSentEvent current_;
  bool has_data_ = false;
};

}  // namespace pitwall::cli
