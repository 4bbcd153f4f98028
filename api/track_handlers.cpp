#include "api/track_handlers.hpp"

#include "api/client_quotas.hpp"
#include "api/pagination.hpp"
#include "api/problem.hpp"
#include "api/resource_json.hpp"
#include "api/stored_track_summary.hpp"
#include "api/track_summary.hpp"
#include "api/uploaded_file.hpp"
#include "storage/content_hash.hpp"
#include "storage/track_store.hpp"

namespace pitwall::api {

namespace {

// An upload whose content is stored already: 200 with that track (its id, name and facts).
ApiResponse storedTrackResponse(const storage::TrackRecord& track) {
  ApiResponse response =
      createdResponse(trackJson(track), "/v1/tracks/" + std::to_string(track.id));
  response.status = 200;
  return response;
}

}  // namespace

ApiResponse createTrack(ServiceContext& ctx, const ApiRequest& request) {
  UploadedFile upload = readUploadedFile(request, "track file", ".csv");
  std::string& content = upload.content;
  const std::string& filename = upload.filename;
  const std::string& name = upload.name;
  // An identical file (canonical bytes, storage/content_hash.hpp) is the track stored already:
  // found before it is parsed again or counted against a quota.
  const std::string content_sha256 = storage::canonicalTextSha256(content);
  const std::string source_sha256 = storage::sha256Hex(content);
  storage::TrackStore store(ctx.db());
  if (const auto existing = store.findByContent(content_sha256, source_sha256)) {
    return storedTrackResponse(*existing);
  }
  checkStoredBytesQuota(ctx.db(), ctx.limits().quotas, request.client, content.size());
  // Parsing and smoothing run where the server says (a child process under a budget).
  const TrackSummary summary = ctx.summarizeTrack(content, filename);

  storage::TrackRecord record;
  record.name = name;
  record.format = summary.format;
  record.filename = filename;
  record.source = std::move(content);
  record.source_sha256 = source_sha256;
  record.content_sha256 = content_sha256;
  record.client = request.client;
  record.facts = dumpJson(summary.facts);
  record.geometry = dumpJson(summary.geometry);
  const auto [stored, created] = store.insertOrFind(record);
  if (!created) return storedTrackResponse(stored);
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
  body["geometry"] = completeTrackSummary(ctx, *track, true).geometry;
  ApiResponse response;
  response.body = dumpJson(body);
  return response;
}

}  // namespace pitwall::api
