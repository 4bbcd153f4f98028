// The reference paths MPC-Curv follows: the race line keeps its shape and the track edges stay
// where they are; the speed profile is the race line's on the path's own arc length.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "fsg_race_line.hpp"
#include "solver/raceline/race_line_error.hpp"
#include "solver/raceline/reference_path.hpp"

namespace pitwall {
namespace {

const RaceLine& fsgLine() {
  static const RaceLine line = raceLineFromResult(test::fsgLto());
  return line;
}

TEST(ReferencePath, RaceLinePathKeepsTheLineAndTheTrackEdges) {
  ASSERT_TRUE(test::fsgLto().solved()) << test::fsgLto().message;
  const Track& track = test::fsgTrack();
  const RaceLine& line = fsgLine();
  const ReferencePath ref = ReferencePath::fromRaceLine(line, track);
  EXPECT_EQ(ref.kind(), ReferencePath::Kind::RaceLine);
  EXPECT_NEAR(ref.length(), line.length_m, 0.01 * line.length_m);
  const double half_car = 0.5 * defaultVehicle().car_width;
  double worst_offset = 0.0, worst_width_error = 0.0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const Eigen::Vector2d p(line.x[i], line.y[i]);
    const Track::Frenet on_path = ref.path().project(p, line.s[i], 10.0);
    worst_offset = std::max(worst_offset, std::abs(on_path.n));
    const Track::Frenet on_centre = track.project(p);
    const double track_width = track.widthLeft(on_centre.s) + track.widthRight(on_centre.s);
    const double wl = ref.path().widthLeft(on_path.s), wr = ref.path().widthRight(on_path.s);
    // The LTO keeps the car's corners inside, so a car centred on the line fits on both sides
    // (up to the small shift of the smoothing).
    EXPECT_GE(wl, half_car - 0.05) << "point " << i;
    EXPECT_GE(wr, half_car - 0.05) << "point " << i;
    // Clipped inner widths (normals would cross) are allowed to be narrower, never wider.
    EXPECT_LE(wl + wr, track_width + 0.1) << "point " << i;
    if (ref.path().clippedNodes() == 0)
      worst_width_error = std::max(worst_width_error, std::abs(wl + wr - track_width));
  }
  EXPECT_LT(worst_offset, 0.1);  // smoothing below two point spacings barely moves the line
  EXPECT_LT(worst_width_error, 0.1);
}

TEST(ReferencePath, SpeedLimitMatchesTheRaceLineAtItsPoints) {
  ASSERT_TRUE(test::fsgLto().solved()) << test::fsgLto().message;
  const RaceLine& line = fsgLine();
  const ReferencePath ref = ReferencePath::fromRaceLine(line, test::fsgTrack());
  for (std::size_t i = 0; i < line.size(); ++i) {
    const Track::Frenet f = ref.path().project({line.x[i], line.y[i]}, line.s[i], 10.0);
    EXPECT_NEAR(ref.speedLimit(f.s), line.vx[i], 0.02 * line.vx[i]) << "point " << i;
  }
  // Periodic in s.
  EXPECT_DOUBLE_EQ(ref.speedLimit(1.0), ref.speedLimit(1.0 + ref.length()));
  EXPECT_DOUBLE_EQ(ref.speedLimit(-1.0), ref.speedLimit(ref.length() - 1.0));
}

TEST(ReferencePath, CenterlinePathCarriesTheRaceLineSpeeds) {
  ASSERT_TRUE(test::fsgLto().solved()) << test::fsgLto().message;
  const Track& track = test::fsgTrack();
  const RaceLine& line = fsgLine();
  const ReferencePath ref = ReferencePath::fromCenterline(track, line);
  EXPECT_EQ(ref.kind(), ReferencePath::Kind::Centerline);
  EXPECT_DOUBLE_EQ(ref.length(), track.length());
  EXPECT_EQ(ref.path().nodeX(), track.nodeX());
  for (std::size_t i = 0; i < line.size(); ++i) {
    const Track::Frenet f = track.project({line.x[i], line.y[i]});
    EXPECT_NEAR(ref.speedLimit(f.s), line.vx[i], 0.03 * line.vx[i]) << "point " << i;
  }
}

TEST(ReferencePath, RaceLineOffTheTrackIsRejected) {
  ASSERT_TRUE(test::fsgLto().solved()) << test::fsgLto().message;
  RaceLine line = fsgLine();
  // Move one point 20 m sideways: far beyond any FS track edge.
  line.x[17] += 20.0 * std::cos(line.psi[17] + 0.5 * M_PI);
  line.y[17] += 20.0 * std::sin(line.psi[17] + 0.5 * M_PI);
  try {
    ReferencePath::fromRaceLine(line, test::fsgTrack());
    FAIL() << "accepted a race line off the track";
  } catch (const RaceLineError& e) {
    EXPECT_EQ(e.index(), 17) << e.what();
  }
}

}  // namespace
}  // namespace pitwall
