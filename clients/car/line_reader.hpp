#pragma once

// Reads newline-terminated lines from a file descriptor with fixed-size buffers: no allocation per
// line and no unbounded growth on a sender that never sends a newline. A line longer than the
// limit is reported as over-long (its rest is skipped up to the next newline) instead of being
// split. It reads the descriptor itself, not through stdio, so that "nothing buffered" is known
// and the wait for more input can be interrupted (signal_flags.hpp) without losing a partial line.

#include <cstddef>
#include <functional>
#include <string_view>
#include <vector>

namespace pitwall::car {

// Owns a file descriptor; closes it on destruction.
class UniqueFd {
 public:
  explicit UniqueFd(int fd = -1) : fd_(fd) {}
  ~UniqueFd();
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  int get() const { return fd_; }
  explicit operator bool() const { return fd_ >= 0; }

 private:
  int fd_;
};

class LineReader {
 public:
  enum class Result { Line, TooLong, End, Interrupted };

  // Called before a read whenever nothing is buffered: true when the descriptor can be read,
  // false to return Interrupted (a signal came) without reading.
  using Wait = std::function<bool(int fd)>;

  // The descriptor is not owned. max_bytes: longest accepted line without its newline. Without
  // a `wait` a read simply blocks.
  LineReader(int fd, std::size_t max_bytes, Wait wait = {});

  // Next line without '\n' (a trailing '\r' is removed) in `line`, valid until the next call.
  // End at end of file or on a read error; a last line without a final newline is still
  // returned. Interrupted when the wait or the read was interrupted by a signal: the part of a
  // line read so far is kept, and the next call goes on with it.
  Result next(std::string_view& line);

 private:
  bool fill();  // false: interrupted

  int fd_;
  Wait wait_;
  std::vector<char> chunk_;  // bytes read but not yet taken
  std::size_t chunk_pos_ = 0;
  std::size_t chunk_end_ = 0;
  bool at_end_ = false;
  std::vector<char> line_;  // the line being assembled
  std::size_t n_ = 0;
  bool too_long_ = false;
  bool any_ = false;
};

}  // namespace pitwall::car
