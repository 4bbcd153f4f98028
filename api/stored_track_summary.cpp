#include "api/stored_track_summary.hpp"

#include "api/problem.hpp"
#include "api/resource_json.hpp"
#include "storage/track_store.hpp"

namespace pitwall::api {

StoredTrackSummary completeTrackSummary(ServiceContext& ctx, const storage::TrackRecord& track,
                                        bool need_geometry) {
  storage::TrackStore store(ctx.db());
  StoredTrackSummary out;
  out.facts = nlohmann::json::parse(track.facts, nullptr, false);
  bool complete = out.facts.is_object() && out.facts.contains("narrowest") &&
                  out.facts.contains("shortest_path_m");
  if (need_geometry && complete) {
    const std::optional<std::string> geometry = store.geometry(track.id);
    if (geometry) {
      out.geometry = nlohmann::json::parse(*geometry, nullptr, false);
    } else {
      complete = false;
    }
  }
  if (complete) return out;
  const std::optional<storage::TrackRecord> full = store.findWithSource(track.id);
  if (!full) throw notFound("track", "no track with id " + std::to_string(track.id));
  const TrackSummary summary = ctx.summarizeTrack(full->source, full->filename);
  store.updateSummary(track.id, full->source.size(), dumpJson(summary.facts),
                      dumpJson(summary.geometry));
  return {summary.facts, summary.geometry};
}

}  // namespace pitwall::api
