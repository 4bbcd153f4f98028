#pragma once

#include "api/api_types.hpp"
#include "api/service_context.hpp"

namespace pitwall::api {

// POST /v1/tracks: multipart/form-data (fields "file", optional "name") or the raw file as the
// body with ?name= and ?filename= (the extension is a format hint).
ApiResponse createTrack(ServiceContext& ctx, const ApiRequest& request);
ApiResponse listTracks(ServiceContext& ctx, const ApiRequest& request);
// With "geometry": centre line, both edges and curvature, for plotting.
ApiResponse getTrack(ServiceContext& ctx, const ApiRequest& request);

}  // namespace pitwall::api
