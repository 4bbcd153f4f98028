#include "clients/car/line_reader.hpp"

#include <unistd.h>

#include <cerrno>
#include <utility>

namespace pitwall::car {

namespace {
constexpr std::size_t kChunkBytes = 64 * 1024;
}

UniqueFd::~UniqueFd() {
  if (fd_ >= 0) ::close(fd_);
}

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

LineReader::LineReader(int fd, std::size_t max_bytes, Wait wait)
    : fd_(fd),
      wait_(std::move(wait)),
      chunk_(kChunkBytes),
      line_(max_bytes + 1) {}  // + a '\r' that is stripped

bool LineReader::fill() {
  if (wait_ && !wait_(fd_)) return false;
  const ssize_t got = ::read(fd_, chunk_.data(), chunk_.size());
  if (got < 0 && errno == EINTR) return false;
  chunk_pos_ = 0;
  chunk_end_ = got > 0 ? static_cast<std::size_t>(got) : 0;
  if (got <= 0) at_end_ = true;  // end of file, or a read error
  return true;
}

LineReader::Result LineReader::next(std::string_view& line) {
  bool newline = false;
  while (!newline) {
    if (chunk_pos_ == chunk_end_) {
      if (at_end_) break;
      if (!fill()) return Result::Interrupted;
      continue;
    }
    const char c = chunk_[chunk_pos_++];
    any_ = true;
    if (c == '\n') {
      newline = true;
    } else if (n_ < line_.size()) {
      line_[n_++] = c;
    } else {
      too_long_ = true;  // keep reading up to the newline, store nothing
    }
  }
  const std::size_t n = n_;
  const bool too_long = too_long_;
  const bool any = any_;
  n_ = 0;
  too_long_ = false;
  any_ = false;
  if (!any) return Result::End;  // end of file (or a read error) before any character
  std::size_t length = n;
  if (!too_long && length > 0 && line_[length - 1] == '\r') --length;
  if (too_long || length + 1 > line_.size()) {
    line = {};
    return Result::TooLong;
  }
  line = std::string_view(line_.data(), length);
  return Result::Line;
}

}  // namespace pitwall::car
