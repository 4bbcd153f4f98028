#include "server/track_parser_process.hpp"

#include <unistd.h>

#include <cerrno>
#include <iostream>
#include <new>
#include <string>

#include "server/track_parse_protocol.hpp"

namespace pitwall::server {

namespace {

std::string readAll(int fd) {
  std::string data;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) {
      data.append(buffer, static_cast<std::size_t>(n));
    } else if (n == 0) {
      return data;
    } else if (errno != EINTR) {
      throw std::runtime_error("cannot read the parse request from stdin");
    }
  }
}

bool writeAll(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno != EINTR) {
      return false;
    }
  }
  return true;
}

}  // namespace

int runTrackParserProcess() {
  try {
    std::string filename, content;
    decodeParseRequest(readAll(STDIN_FILENO), filename, content);
    nlohmann::json answer;
    try {
      answer = parseAnswerJson(api::summarizeTrack(content, filename));
    } catch (const api::ApiError& e) {
      answer = parseAnswerJson(e);
    }
    // Invalid UTF-8 echoed from the file is replaced, as the server does in every response.
    const std::string text = answer.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    return writeAll(STDOUT_FILENO, text) ? 0 : 1;
  } catch (const std::bad_alloc&) {
    return kParserOutOfMemoryExit;
  } catch (const std::exception& e) {
    std::cerr << "pitwall-server --parse-track: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace pitwall::server
