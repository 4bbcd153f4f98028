#include "solver/track/track.hpp"

#include <cstdio>

#include "solver/track/track_error.hpp"

namespace pitwall {

void checkTrackFitsCar(const Track& track, double car_width_m) {
  const auto& s = track.nodeS();
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double width = track.nodeWidthLeft()[k] + track.nodeWidthRight()[k];
    if (width < car_width_m) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "at s = %.2f m (%.2f, %.2f) the track is %.2f m wide, narrower than the car "
                    "with its edge margins (%.2f m)",
                    s[k], track.nodeX()[k], track.nodeY()[k], width, car_width_m);
      throw TrackError("too_narrow", text, std::nullopt, static_cast<int>(k));
    }
  }
}

}  // namespace pitwall
