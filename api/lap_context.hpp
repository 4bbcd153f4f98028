#pragma once

#include "api/job_laps.hpp"
#include "api/sector_choice.hpp"
#include "api/service_context.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall::api {

// What a request about laps reads besides the laps: the vehicle whose friction envelope is drawn
// and whose grip finds the corners, and the sectors it asked for on the laps' track.
VehicleParams storedVehicle(ServiceContext& ctx, std::int64_t vehicle_id);
SectorChoice requestedSectors(ServiceContext& ctx, const ApiRequest& request, const JobLaps& laps,
                              const VehicleParams& vehicle);

}  // namespace pitwall::api
