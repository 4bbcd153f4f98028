// One corridor for both levels: the LTO plans the car's outline edge_margin inside the track
// edges, the corridor MPC-Curv keeps. Checked against an independent construction of the same
// problem (the track narrowed by the margin, planned with none), against the exported rows
// themselves, and through the files that record it.
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "solver/lto/lto_solver.hpp"
#include "solver/lto/race_line_export.hpp"
#include "solver/model/constraints.hpp"
#include "solver/raceline/race_line_file.hpp"
#include "solver/track/track.hpp"
#include "solver/vehicle/default_vehicle.hpp"
#include "tests/unit/raceline/fsg_race_line.hpp"
#include "tests/unit/track/synthetic_tracks.hpp"

namespace pitwall {
namespace {

std::vector<CenterlinePoint> stadiumOfWidth(double half_width) {
  return test::stadium(40.0, 12.0, 1.0, half_width);
}

TEST(LtoCorridor, AMarginIsTheTrackNarrowedByIt) {
  const double margin = 0.25;
  VehicleParams with_margin = defaultVehicle();
  with_margin.edge_margin = margin;
  VehicleParams without = defaultVehicle();
  without.edge_margin = 0.0;
  LtoOptions o;
  o.nodes = 150;
  const LtoResult a = solveLto(Track::fromCenterline(stadiumOfWidth(2.5)), with_margin, o);
  const LtoResult b = solveLto(Track::fromCenterline(stadiumOfWidth(2.5 - margin)), without, o);
  ASSERT_TRUE(a.solved()) << a.message;
  ASSERT_TRUE(b.solved()) << b.message;
  EXPECT_NEAR(a.lap_time_s, b.lap_time_s, 1e-5 * b.lap_time_s);
  EXPECT_NEAR(a.min_corridor_clearance_m, b.min_corridor_clearance_m, 1e-5);
  EXPECT_GE(a.min_corridor_clearance_m, 0.0);
  EXPECT_EQ(a.corridor.edge_margin_m, margin);
  EXPECT_EQ(b.corridor.edge_margin_m, 0.0);
  // And the margin costs time: the same track without it is faster.
  const LtoResult wide = solveLto(Track::fromCenterline(stadiumOfWidth(2.5)), without, o);
  ASSERT_TRUE(wide.solved()) << wide.message;
  EXPECT_LT(wide.lap_time_s, a.lap_time_s - 1e-3);
}

TEST(LtoCorridor, NoExportedRowLeavesTheCorridorAndTheResultSaysHowCloseItComes) {
  const LtoResult& r = test::fsgLto();
  ASSERT_TRUE(r.solved()) << r.message;
  const VehicleParams p = defaultVehicle();
  const Track& track = test::fsgTrack();
  double nearest = 1e9;
  for (const RaceLinePoint& pt : r.points) {
    const auto rows = trackConstraints(p, State{pt.n, pt.mu, pt.vx, pt.vy, pt.r, pt.delta, pt.T});
    const double left = track.widthLeft(pt.s) - p.edge_margin;
    const double right = track.widthRight(pt.s) - p.edge_margin;
    nearest = std::min({nearest, left - rows[0], left - rows[1], right - rows[2], right - rows[3]});
  }
  EXPECT_GE(nearest, 0.0);
  EXPECT_NEAR(r.min_corridor_clearance_m, nearest, 1e-12);
  // The line uses the corridor: it touches it somewhere (the allowance for the rows between
  // collocation points is 5 mm).
  EXPECT_LT(r.min_corridor_clearance_m, 0.006);
}

TEST(LtoCorridor, BothRaceLineFormatsRecordTheCorridor) {
  const LtoResult& r = test::fsgLto();
  ASSERT_TRUE(r.solved()) << r.message;
  for (const RaceLineFormat format : {RaceLineFormat::Tum, RaceLineFormat::Json}) {
    std::ostringstream out;
    writeRaceLine(out, r, format);
    const RaceLine line =
        parseRaceLine(out.str(), format == RaceLineFormat::Tum ? "line.csv" : "line.json");
    ASSERT_TRUE(line.corridor.has_value()) << toString(format);
    EXPECT_TRUE(sameCorridor(*line.corridor, corridorOf(defaultVehicle()))) << toString(format);
  }
  EXPECT_TRUE(raceLineFromResult(r).corridor.has_value());
}

}  // namespace
}  // namespace pitwall
