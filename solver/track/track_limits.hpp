#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include <Eigen/Core>

// Size limits of an imported track, checked before any algorithm that is worse than linear
// (codes and values in docs/tracks.md). Each is far beyond any real circuit: the Nordschleife
// is 21 km, an FS cone course under 1.5 km with about 200 cones a side.
namespace pitwall {

inline constexpr std::size_t kMaxCenterlinePoints = 100000;
inline constexpr std::size_t kMaxConesPerSide = 1000;
inline constexpr double kMaxConeCourseLength = 5000.0;  // [m] per boundary loop
inline constexpr double kMaxCoordinate = 1e6;           // [m] |x| and |y|

// TrackError "too_many_points" naming `what` ("the centre line", "X_i/Y_i") and the count.
void checkPointCount(const std::string& what, std::size_t count);
// TrackError "too_many_cones".
void checkConeCount(const std::string& side, std::size_t count);
// TrackError "too_long": a cone boundary loop longer than kMaxConeCourseLength.
void checkConeCourseLength(const std::string& side, double length_m);
// TrackError "implausible_units" when |x| or |y| is over kMaxCoordinate (`where`: "point 12").
void checkCoordinate(const std::string& where, const Eigen::Vector2d& p,
                     std::optional<int> line = std::nullopt,
                     std::optional<int> index = std::nullopt);

}  // namespace pitwall
