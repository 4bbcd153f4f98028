#include "solver/vehicle/model_kind.hpp"

namespace pitwall {

const char* toString(ModelKind kind) {
  return kind == ModelKind::Car ? "car" : "paper";
}

std::optional<ModelKind> parseModelKind(std::string_view s) {
  if (s == "paper") return ModelKind::Paper;
  if (s == "car") return ModelKind::Car;
  return std::nullopt;
}

std::string modelComment(ModelKind kind) {
  return std::string("model: ") + toString(kind);
}

std::optional<ModelKind> parseModelComment(std::string_view line) {
  constexpr std::string_view kPrefix = "model: ";
  const std::size_t start = line.find_first_not_of("# \t");
  if (start == std::string_view::npos || line.substr(start, kPrefix.size()) != kPrefix) {
    return std::nullopt;
  }
  std::string_view name = line.substr(start + kPrefix.size());
  const std::size_t end = name.find_last_not_of(" \t\r");
  name = end == std::string_view::npos ? std::string_view() : name.substr(0, end + 1);
  return parseModelKind(name);
}

std::optional<std::string> modelMismatch(std::optional<ModelKind> line, ModelKind controller) {
  if (!line || *line == controller) return std::nullopt;
  return std::string("the race line was planned with the ") + toString(*line) +
         " model, the controller predicts with the " + toString(controller) + " model (--model)";
}

}  // namespace pitwall
