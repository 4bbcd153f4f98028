#pragma once

#include <optional>
#include <stdexcept>
#include <string>

namespace pitwall {

// Every problem found while importing or validating a track. The message always says what is
// wrong and where (line, point/cone index, s, x/y); the structured fields let the API map the
// error to a problem+json response without parsing the text.
class TrackError : public std::runtime_error {
 public:
  TrackError(std::string code, const std::string& message, std::optional<int> line = std::nullopt,
             std::optional<int> index = std::nullopt);

  // Stable machine-readable code, e.g. "not_closed" (see docs/tracks.md for the list).
  const std::string& code() const noexcept { return code_; }
  // 1-based line of the input file, when the problem comes from one line.
  std::optional<int> line() const noexcept { return line_; }
  // 0-based point or cone index, when the problem concerns one point or cone.
  std::optional<int> index() const noexcept { return index_; }

 private:
  std::string code_;
  std::optional<int> line_;
  std::optional<int> index_;
};

}  // namespace pitwall
