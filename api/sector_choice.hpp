#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/api_types.hpp"
#include "solver/analysis/driven_laps.hpp"
#include "solver/analysis/lap_sectors.hpp"
#include "solver/vehicle/vehicle_params.hpp"

namespace pitwall::api {

// The sectors a request asks for: ?sectors=corners (the default: corners found from the track's
// curvature, each from its braking point to its exit, and the straights between), ?sectors=K
// (K equal-length sectors, 3 to 100), or ?sector_starts=s1,s2,... (sectors starting at those s
// values, in metres from the start line). 400 invalid_parameter naming which otherwise.
struct SectorRequest {
  enum class Mode { Corners, Equal, User } mode = Mode::Corners;
  int count = 10;
  std::vector<double> starts_m;
};
SectorRequest sectorRequestOf(const ApiRequest& request);

struct SectorChoice {
  std::string source;  // "corners" | "equal" | "user"
  std::vector<Sector> sectors;
  std::optional<double> curvature_threshold_per_m;  // corners
};

// The track's centre-line curvature from its stored plotting geometry (s, curvature).
CurvatureProfile curvatureOfGeometry(const nlohmann::json& geometry);

// The sectors of `request` on a track of this length; corners are found with `reference` (the
// plan the laps are measured against: the same sectors for every lap driven on it) and the
// lateral grip of `vehicle` at the reference's top speed.
SectorChoice chooseSectors(const SectorRequest& request, double length_m,
                           const CurvatureProfile& curvature, const DrivenLap& reference,
                           const VehicleParams& vehicle);

nlohmann::json sectorChoiceJson(const SectorChoice& choice);

}  // namespace pitwall::api
