#pragma once

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "solver/track/track.hpp"

namespace pitwall::api {

// What an upload is stored with besides its bytes: the detected format, the facts of the built
// track and its geometry for plotting. This is all a request needs of the parsed track, so the
// parsing and smoothing can happen in another process and come back as JSON.
struct TrackSummary {
  std::string format;       // "tum_csv", ...
  nlohmann::json facts;     // length_m, points, widths, curvature, spacing, ...
  nlohmann::json geometry;  // centre line, both edges and curvature, at most 2000 points
};

// Parses and smooths an upload in this process. Throws ApiError 422 track_rejected naming the
// track's fault (code, and line or index where the format has them).
TrackSummary summarizeTrack(const std::string& content, const std::string& filename);

// Geometry of a built track (tracks stored before geometry was stored at upload).
nlohmann::json trackGeometryJson(const Track& track);

// The summary as JSON and back; fromJson throws std::invalid_argument on another shape.
nlohmann::json trackSummaryToJson(const TrackSummary& summary);
TrackSummary trackSummaryFromJson(const nlohmann::json& json);

// How the server summarizes uploads: in this process (tests of the handlers) or in a child
// process under a time and memory budget (pitwall-server). Throws ApiError.
using TrackSummarizer =
    std::function<TrackSummary(const std::string& content, const std::string& filename)>;

}  // namespace pitwall::api
