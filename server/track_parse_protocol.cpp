#include "server/track_parse_protocol.hpp"

#include <stdexcept>

namespace pitwall::server {

std::string encodeParseRequest(const std::string& filename, const std::string& content) {
  std::string request = std::to_string(filename.size()) + "\n" + filename;
  request += content;
  return request;
}

void decodeParseRequest(std::string_view request, std::string& filename, std::string& content) {
  const std::size_t newline = request.find('\n');
  if (newline == std::string_view::npos || newline == 0 || newline > 8) {
    throw std::invalid_argument("parse request: no filename length line");
  }
  std::size_t length = 0;
  for (const char c : request.substr(0, newline)) {
    if (c < '0' || c > '9') throw std::invalid_argument("parse request: bad filename length");
    length = length * 10 + static_cast<std::size_t>(c - '0');
  }
  if (request.size() - newline - 1 < length) {
    throw std::invalid_argument("parse request: shorter than its filename");
  }
  filename = std::string(request.substr(newline + 1, length));
  content = std::string(request.substr(newline + 1 + length));
}

nlohmann::json parseAnswerJson(const api::TrackSummary& summary) {
  return {{"summary", api::trackSummaryToJson(summary)}};
}

nlohmann::json parseAnswerJson(const api::ApiError& problem) {
  return {{"problem",
           {{"status", problem.status()},
            {"type", problem.type()},
            {"title", problem.title()},
            {"detail", problem.what()},
            {"extra", problem.extra()}}}};
}

api::TrackSummary summaryFromParseAnswer(const nlohmann::json& answer) {
  if (answer.is_object() && answer.contains("summary")) {
    return api::trackSummaryFromJson(answer["summary"]);
  }
  if (answer.is_object() && answer.contains("problem") && answer["problem"].is_object()) {
    const nlohmann::json& p = answer["problem"];
    throw api::ApiError(p.at("status").get<int>(), p.at("type").get<std::string>(),
                        p.at("title").get<std::string>(), p.at("detail").get<std::string>(),
                        p.at("extra"));
  }
  throw std::invalid_argument("track parser answer has neither summary nor problem");
}

}  // namespace pitwall::server
