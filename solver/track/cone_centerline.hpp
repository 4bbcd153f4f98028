#pragma once

#include "solver/track/cone_map.hpp"
#include "solver/track/track_source.hpp"

namespace pitwall {

// Reconstructs the centre line and widths of a closed course from its boundary cones (method in
// docs/tracks.md). Throws TrackError "cones_unpaired" or "not_closed" naming the cone at fault.
TrackSource centerlineFromCones(const ConeMap& cones, TrackFormat format);

}  // namespace pitwall
