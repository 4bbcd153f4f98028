#pragma once

#include <optional>
#include <stdexcept>
#include <string>

namespace pitwall {

// Every problem found while reading or checking a race line. The message says what is wrong and
// where (file line for text formats, point index for all), so a user can fix the file.
class RaceLineError : public std::runtime_error {
 public:
  RaceLineError(const std::string& message, std::optional<int> line = std::nullopt,
                std::optional<int> index = std::nullopt);

  // 1-based line of the input file, when the problem comes from one line.
  std::optional<int> line() const noexcept { return line_; }
  // 0-based point index, when the problem concerns one point.
  std::optional<int> index() const noexcept { return index_; }

 private:
  std::optional<int> line_;
  std::optional<int> index_;
};

}  // namespace pitwall
