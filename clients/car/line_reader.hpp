#pragma once

// Reads newline-terminated lines from a FILE* with a fixed-size buffer: no allocation per line
// and no unbounded growth on a sender that never sends a newline. A line longer than the limit is
// reported as over-long (its rest is skipped up to the next newline) instead of being split.

#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace pitwall::car {

// Owns a FILE* opened by path; closes it on destruction.
struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

class LineReader {
 public:
  enum class Result { Line, TooLong, End };

  // The stream is not owned. max_bytes: longest accepted line without its newline.
  LineReader(std::FILE* stream, std::size_t max_bytes);

  // Next line without '\n' (a trailing '\r' is removed) in `line`, valid until the next call.
  // End at end of file or on a read error (EINTR from a signal included); a last line without a
  // final newline is still returned.
  Result next(std::string_view& line);
  bool error() const { return std::ferror(stream_) != 0; }

 private:
  std::FILE* stream_;
  std::vector<char> buffer_;
};

}  // namespace pitwall::car
