#pragma once

#include <cstdint>

#include "api/service_context.hpp"
#include "api/track_summary.hpp"
#include "storage/records.hpp"

namespace pitwall::api {

// The facts and geometry of a stored track as a request needs them, without building the track
// in the request's thread. Tracks stored before the summary was complete (no geometry before
// schema version 4, no narrowest point before version 7, no shortest path, shortest_path_m,
// before the frontier's build) are summarized once more by the server's summarizer (the budgeted
// parser process) and the summary is stored, so each such track is rebuilt at most once. Throws
// what the summarizer throws (422, 503 parser_busy).
struct StoredTrackSummary {
  nlohmann::json facts;
  nlohmann::json geometry;
};
StoredTrackSummary completeTrackSummary(ServiceContext& ctx, const storage::TrackRecord& track,
                                        bool need_geometry);

}  // namespace pitwall::api
