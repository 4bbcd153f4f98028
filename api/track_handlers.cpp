#include "api/track_handlers.hpp"

#include <algorithm>
#include <cmath>

#include "api/pagination.hpp"
#include "api/problem.hpp"
#include "api/resource_json.hpp"
#include "solver/track/track.hpp"
#include "solver/track/track_error.hpp"
#include "solver/track/track_source.hpp"
#include "storage/content_hash.hpp"
#include "storage/track_store.hpp"

namespace pitwall::api {

namespace {

constexpr std::size_t kMaxGeometryPoints = 2000;

ApiError trackRejected(const TrackError& e) {
  nlohmann::json extra = {{"code", e.code()}};
  if (e.line()) extra["line"] = *e.line();
  if (e.index()) extra["index"] = *e.index();
  return ApiError(422, "track_rejected", "Track rejected", e.what(), extra);
}

Track buildTrack(const std::string& content, const std::string& filename) {
  try {
    return Track::fromSource(parseTrack(content, filename));
  } catch (const TrackError& e) {
    throw trackRejected(e);
  }
}

std::string defaultFilename(const ApiRequest& request) {
  const std::string type = request.header("content-type").value_or("");
  if (type.find("json") != std::string::npos) return "upload.json";
  if (type.find("yaml") != std::string::npos) return "upload.yaml";
  return "upload.csv";
}

std::string stem(const std::string& filename) {
  const std::size_t slash = filename.find_last_of("/\\");
  std::string base = slash == std::string::npos ? filename : filename.substr(slash + 1);
  const std::size_t dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

void checkName(const std::string& name, const std::string& field) {
  if (name.empty()) throw invalidField(field, "must not be empty");
  if (name.size() > 200) throw invalidField(field, "longer than 200 characters");
  for (const char c : name) {
    if (static_cast<unsigned char>(c) < 0x20) {
      throw invalidField(field, "must not contain control characters");
    }
  }
}

nlohmann::json trackFacts(const Track& track, const TrackSource& source) {
  const double kmax = track.maxAbsCurvature();
  return {{"length_m", track.length()},
          {"points", source.points.size()},
          {"from_cones", source.from_cones},
          {"min_width_m", track.minWidth()},
          {"max_width_m", track.maxWidth()},
          {"max_abs_curvature_per_m", kmax},
          {"min_radius_m", kmax > 0 ? nlohmann::json(1.0 / kmax) : nlohmann::json(nullptr)},
          {"node_spacing_m", track.nodeSpacing()},
          {"clipped_nodes", track.clippedNodes()}};
}

nlohmann::json geometryJson(const Track& track) {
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

}  // namespace

ApiResponse createTrack(ServiceContext& ctx, const ApiRequest& request) {
  std::string content, filename, name;
  if (!request.form.empty()) {
    const auto file = request.form.find("file");
    if (file == request.form.end()) {
      throw invalidField("file", "multipart upload needs a part named \"file\"");
    }
    filename = file->second.first.empty() ? defaultFilename(request) : file->second.first;
    content = file->second.second;
    const auto n = request.form.find("name");
    name = n != request.form.end() && !n->second.second.empty() ? n->second.second : stem(filename);
  } else {
    content = request.body;
    filename = request.queryValue("filename").value_or(defaultFilename(request));
    name = request.queryValue("name").value_or(stem(filename));
  }
  checkName(name, "name");
  if (filename.size() > 255) throw invalidField("filename", "longer than 255 characters");
  if (content.empty()) {
    throw badRequest("empty_upload",
                     "the upload is empty: send the track file as the body or "
                     "as the multipart part \"file\"");
  }
  TrackSource source;
  try {
    source = parseTrack(content, filename);
  } catch (const TrackError& e) {
    throw trackRejected(e);
  }
  Track track = [&] {
    try {
      return Track::fromSource(source);
    } catch (const TrackError& e) {
      throw trackRejected(e);
    }
  }();

  storage::TrackRecord record;
  record.name = name;
  record.format = toString(source.format);
  record.filename = filename;
  record.source = content;
  record.source_sha256 = storage::sha256Hex(content);
  record.facts = dumpJson(trackFacts(track, source));
  record.geometry = dumpJson(geometryJson(track));
  const storage::TrackRecord stored = storage::TrackStore(ctx.db()).insert(record);

  return createdResponse(trackJson(stored), "/v1/tracks/" + std::to_string(stored.id));
}

ApiResponse listTracks(ServiceContext& ctx, const ApiRequest& request) {
  const Page page = parsePage(request, ctx.limits().page_limit_max);
  const auto tracks = storage::TrackStore(ctx.db()).list(page.before_id, page.limit);
  return pageResponse(tracks, page, trackJson);
}

ApiResponse getTrack(ServiceContext& ctx, const ApiRequest& request) {
  const std::int64_t id = pathId(request);
  const auto track = storage::TrackStore(ctx.db()).find(id);
  if (!track) throw notFound("track", "no track with id " + std::to_string(id));
  nlohmann::json body = trackJson(*track);
  // Stored at upload; only tracks from before migration 4 are rebuilt here.
  body["geometry"] = track->geometry ? nlohmann::json::parse(*track->geometry, nullptr, false)
                                     : geometryJson(buildTrack(track->source, track->filename));
  ApiResponse response;
  response.body = dumpJson(body);
  return response;
}

}  // namespace pitwall::api
