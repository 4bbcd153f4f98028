#include "api/track_summary.hpp"

#include <algorithm>
#include <stdexcept>

#include "api/problem.hpp"
#include "solver/lto/lap_energy.hpp"
#include "solver/track/track_error.hpp"
#include "solver/track/track_source.hpp"

namespace pitwall::api {

namespace {

constexpr std::size_t kMaxGeometryPoints = 2000;

ApiError trackRejected(const TrackError& e) {
  nlohmann::json extra = {{"code", e.code()}};
  if (e.line()) extra["line"] = *e.line();
  if (e.index()) extra["index"] = *e.index();
  return ApiError(422, "track_rejected", "Track rejected", e.what(), extra);
}

// The node where the track is narrowest (N_L + N_R, what checkTrackFitsCar compares): job
// admission names it for a car that does not fit without building the track again.
nlohmann::json narrowestPoint(const Track& track) {
  const std::vector<double>& s = track.nodeS();
  std::size_t best = 0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    if (track.nodeWidthLeft()[k] + track.nodeWidthRight()[k] <
        track.nodeWidthLeft()[best] + track.nodeWidthRight()[best]) {
      best = k;
    }
  }
  if (s.empty()) return nullptr;
  return {{"node", best},
          {"s_m", s[best]},
          {"x_m", track.nodeX()[best]},
          {"y_m", track.nodeY()[best]},
          {"width_m", track.nodeWidthLeft()[best] + track.nodeWidthRight()[best]}};
}

nlohmann::json trackFacts(const Track& track, const TrackSource& source) {
  const double kmax = track.maxAbsCurvature();
  return {{"length_m", track.length()},
          {"narrowest", narrowestPoint(track)},
          {"points", source.points.size()},
          {"from_cones", source.from_cones},
          {"min_width_m", track.minWidth()},
          {"max_width_m", track.maxWidth()},
          {"max_abs_curvature_per_m", kmax},
          {"min_radius_m", kmax > 0 ? nlohmann::json(1.0 / kmax) : nlohmann::json(nullptr)},
          {"node_spacing_m", track.nodeSpacing()},
          {"shortest_path_m", shortestPathM(track)},
          {"clipped_nodes", track.clippedNodes()}};
}

}  // namespace

TrackSummary summarizeTrack(const std::string& content, const std::string& filename) {
  try {
    const TrackSource source = parseTrack(content, filename);
    const Track track = Track::fromSource(source);
    return {toString(source.format), trackFacts(track, source), trackGeometryJson(track)};
  } catch (const TrackError& e) {
    throw trackRejected(e);
  }
}

nlohmann::json trackGeometryJson(const Track& track) {
  const std::vector<double>& s = track.nodeS();
  const std::size_t stride =
      std::max<std::size_t>(1, (s.size() + kMaxGeometryPoints - 1) / kMaxGeometryPoints);
  nlohmann::json g = {{"s", nlohmann::json::array()},       {"x", nlohmann::json::array()},
                      {"y", nlohmann::json::array()},       {"left_x", nlohmann::json::array()},
                      {"left_y", nlohmann::json::array()},  {"right_x", nlohmann::json::array()},
                      {"right_y", nlohmann::json::array()}, {"curvature", nlohmann::json::array()}};
  for (std::size_t i = 0; i < s.size(); i += stride) {
    const Eigen::Vector2d left = track.toCartesian(s[i], track.nodeWidthLeft()[i]);
    const Eigen::Vector2d right = track.toCartesian(s[i], -track.nodeWidthRight()[i]);
    g["s"].push_back(s[i]);
    g["x"].push_back(track.nodeX()[i]);
    g["y"].push_back(track.nodeY()[i]);
    g["left_x"].push_back(left.x());
    g["left_y"].push_back(left.y());
    g["right_x"].push_back(right.x());
    g["right_y"].push_back(right.y());
    g["curvature"].push_back(track.nodeCurvature()[i]);
  }
  return g;
}

nlohmann::json trackSummaryToJson(const TrackSummary& summary) {
  return {{"format", summary.format}, {"facts", summary.facts}, {"geometry", summary.geometry}};
}

TrackSummary trackSummaryFromJson(const nlohmann::json& json) {
  if (!json.is_object() || !json.contains("format") || !json["format"].is_string() ||
      !json.contains("facts") || !json["facts"].is_object() || !json.contains("geometry") ||
      !json["geometry"].is_object()) {
    throw std::invalid_argument("not a track summary (format, facts, geometry)");
  }
  return {json["format"].get<std::string>(), json["facts"], json["geometry"]};
}

}  // namespace pitwall::api
