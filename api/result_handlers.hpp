#pragma once

#include "api/api_types.hpp"
#include "api/service_context.hpp"

namespace pitwall::api {

// GET /v1/jobs/{id}/raceline?format=tum|csv|json (or Accept): the stored bytes with a
// content-hash ETag; If-None-Match gives 304.
ApiResponse getJobRaceLine(ServiceContext& ctx, const ApiRequest& request);
// GET /v1/tracks/{id}/raceline?vehicle_id=: the newest succeeded LTO's race line for the car.
ApiResponse getTrackRaceLine(ServiceContext& ctx, const ApiRequest& request);
// GET /v1/jobs/{id}/log: a sim job's per-step CSV log.
ApiResponse getSimLog(ServiceContext& ctx, const ApiRequest& request);
// GET /v1/jobs/{id}/residuals: a succeeded identify job's residuals per sample (CSV).
ApiResponse getIdentifyResiduals(ServiceContext& ctx, const ApiRequest& request);

// The job_files names the worker writes.
inline constexpr const char* kRaceLineTumFile = "raceline.tum.csv";
inline constexpr const char* kRaceLineCsvFile = "raceline.full.csv";
inline constexpr const char* kRaceLineJsonFile = "raceline.json";
inline constexpr const char* kSimLogFile = "sim_log.csv";
inline constexpr const char* kIdentifyResidualsFile = "identify_residuals.csv";

}  // namespace pitwall::api
