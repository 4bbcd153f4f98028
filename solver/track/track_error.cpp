#include "solver/track/track_error.hpp"

#include <utility>

namespace pitwall {

TrackError::TrackError(std::string code, const std::string& message, std::optional<int> line,
                       std::optional<int> index)
    : std::runtime_error(code + ": " + message),
      code_(std::move(code)),
      line_(line),
      index_(index) {}

}  // namespace pitwall
