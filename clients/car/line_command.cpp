#include "clients/car/line_command.hpp"

#include <nlohmann/json.hpp>

namespace pitwall::car {

std::optional<LoadLineRequest> parseLineCommand(std::string_view line) {
  // A state never pays for a second parse: only a line that names the command is read here.
  if (line.find("\"load_line\"") == std::string_view::npos) return std::nullopt;
  const nlohmann::json message = nlohmann::json::parse(line, nullptr, false);
  if (!message.is_object()) return std::nullopt;
  const auto type = message.find("type");
  if (type == message.end() || !type->is_string() || *type != "load_line") return std::nullopt;
  LoadLineRequest request;
  const auto path = message.find("path");
  if (path == message.end()) {
    request.error = "field 'path' is missing: the race line file to load";
  } else if (!path->is_string()) {
    request.error = "field 'path' is not a string";
  } else {
    request.path = path->get<std::string>();
    if (request.path.empty()) {
      request.error = "field 'path' is empty";
    } else if (request.path.size() > kMaxLinePathBytes) {
      request.error = "field 'path' is longer than " + std::to_string(kMaxLinePathBytes) + " bytes";
    } else if (request.path.find('\0') != std::string::npos) {
      request.error = "field 'path' holds a NUL byte";
    }
  }
  return request;
}

}  // namespace pitwall::car
