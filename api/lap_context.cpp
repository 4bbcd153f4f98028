#include "api/lap_context.hpp"

#include "api/problem.hpp"
#include "api/stored_track_summary.hpp"
#include "solver/vehicle/vehicle_json.hpp"
#include "storage/track_store.hpp"
#include "storage/vehicle_store.hpp"

namespace pitwall::api {

VehicleParams storedVehicle(ServiceContext& ctx, std::int64_t vehicle_id) {
  const auto record = storage::VehicleStore(ctx.db()).find(vehicle_id);
  if (!record) throw notFound("vehicle", "no vehicle with id " + std::to_string(vehicle_id));
  return vehicleFromJson(nlohmann::json::parse(record->params));
}

SectorChoice requestedSectors(ServiceContext& ctx, const ApiRequest& request, const JobLaps& laps,
                              const VehicleParams& vehicle) {
  const SectorRequest wanted = sectorRequestOf(request);
  CurvatureProfile curvature;
  if (wanted.mode == SectorRequest::Mode::Corners) {
    const auto track = storage::TrackStore(ctx.db()).find(laps.track_id);
    if (!track) throw notFound("track", "no track with id " + std::to_string(laps.track_id));
    curvature = curvatureOfGeometry(completeTrackSummary(ctx, *track, true).geometry);
  }
  try {
    return chooseSectors(wanted, laps.track_length_m, curvature, laps.plan, vehicle);
  } catch (const std::invalid_argument& e) {
    // The stored geometry and race line are the server's own: one that does not fit is its fault.
    throw ApiError(500, "stored_result_unreadable", "Stored track or race line unreadable",
                   std::string("finding the corners of track ") + std::to_string(laps.track_id) +
                       ": " + e.what());
  }
}

}  // namespace pitwall::api
