#include "clients/car/line_reader.hpp"

namespace pitwall::car {

LineReader::LineReader(std::FILE* stream, std::size_t max_bytes)
    : stream_(stream), buffer_(max_bytes + 1) {}  // + a '\r' that is stripped

LineReader::Result LineReader::next(std::string_view& line) {
  std::size_t n = 0;
  bool too_long = false;
  bool any = false;
  int c = 0;
  while ((c = std::fgetc(stream_)) != EOF) {
    any = true;
    if (c == '\n') break;
    if (n < buffer_.size()) {
      buffer_[n++] = static_cast<char>(c);
    } else {
      too_long = true;  // keep reading up to the newline, store nothing
    }
  }
  if (!any) return Result::End;  // end of file (or a read error) before any character
  if (!too_long && n > 0 && buffer_[n - 1] == '\r') --n;
  if (too_long || n + 1 > buffer_.size()) {
    line = {};
    return Result::TooLong;
  }
  line = std::string_view(buffer_.data(), n);
  return Result::Line;
}

}  // namespace pitwall::car
