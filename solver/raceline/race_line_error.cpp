#include "solver/raceline/race_line_error.hpp"

namespace pitwall {

RaceLineError::RaceLineError(const std::string& message, std::optional<int> line,
                             std::optional<int> index)
    : std::runtime_error(message), line_(line), index_(index) {}

}  // namespace pitwall
