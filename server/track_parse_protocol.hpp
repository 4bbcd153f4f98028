#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/problem.hpp"
#include "api/track_summary.hpp"

namespace pitwall::server {

// What the server and its track parser process (pitwall-server --parse-track) exchange over
// their pipes. Request on the parser's stdin: the filename's length in decimal, '\n', the
// filename, then the file's bytes to EOF (a filename in argv could not carry every byte a
// client may send). Answer on its stdout: one JSON document, {"summary": ...} or
// {"problem": {status, type, title, detail, extra}} for a track the parser refused.
inline constexpr const char* kParseTrackFlag = "--parse-track";
// The parser's exit code when an allocation failed (RLIMIT_AS): the memory budget ran out.
inline constexpr int kParserOutOfMemoryExit = 3;

std::string encodeParseRequest(const std::string& filename, const std::string& content);
// Throws std::invalid_argument when the framing is broken.
void decodeParseRequest(std::string_view request, std::string& filename, std::string& content);

nlohmann::json parseAnswerJson(const api::TrackSummary& summary);
nlohmann::json parseAnswerJson(const api::ApiError& problem);
// The summary, or throws the parser's ApiError; std::invalid_argument for another shape.
api::TrackSummary summaryFromParseAnswer(const nlohmann::json& answer);

}  // namespace pitwall::server
