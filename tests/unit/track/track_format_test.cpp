// Format detection and the tolerant details of the text formats.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include <nlohmann/json.hpp>

#include "solver/track/track.hpp"
#include "solver/track/track_source.hpp"
#include "synthetic_tracks.hpp"

namespace pitwall {
namespace {

TEST(TrackFormat, TumCsvWithCrlfSemicolonsCommentsAndBlankLines) {
  const std::string text =
      "# exported by hand\r\n# x_m; y_m; w_tr_right_m; w_tr_left_m\r\n\r\n 1.5 ; 2.5 ; 3 ; 4 \r\n"
      "# a comment in between\r\n2;3;3;4\r\n";
  const TrackSource source = parseTrack(text, "track.csv");
  EXPECT_EQ(source.format, TrackFormat::TumCsv);
  ASSERT_EQ(source.points.size(), 2u);
  EXPECT_DOUBLE_EQ(source.points[0].x, 1.5);
  EXPECT_DOUBLE_EQ(source.points[0].w_right, 3.0);
  EXPECT_DOUBLE_EQ(source.points[0].w_left, 4.0);
  EXPECT_EQ(source.source_lines, (std::vector<int>{4, 6}));
}

TEST(TrackFormat, EpflHeaderWithAndWithoutHash) {
  EXPECT_EQ(parseTrack("x,y,right_width,left_width\n0,0,1,1\n", "a.csv").format,
            TrackFormat::EpflCsv);
  EXPECT_EQ(parseTrack("# x,y,right_width,left_width\n0,0,1,1\n", "a.csv").format,
            TrackFormat::EpflCsv);
  EXPECT_EQ(parseTrack("0,0,1,1\n1,0,1,1\n", "a.csv").format, TrackFormat::TumCsv);
}

TEST(TrackFormat, ExplicitlyClosedFileDropsTheRepeatedPoint) {
  auto points = test::circle(30.0, 40, 3.0, 3.0);
  points.push_back(points.front());
  const TrackSource source = parseTrack(test::toCsv(points), "closed.csv");
  EXPECT_EQ(source.points.size(), 40u);
  EXPECT_EQ(source.source_lines.size(), 40u);
  EXPECT_NO_THROW(Track::fromSource(source));
}

TEST(TrackFormat, PitwallJson) {
  const auto points = test::circle(30.0, 40, 3.0, 2.5);
  nlohmann::json json;
  for (const auto& p : points) {
    json["x"].push_back(p.x);
    json["y"].push_back(p.y);
    json["w_right"].push_back(p.w_right);
    json["w_left"].push_back(p.w_left);
  }
  const TrackSource source = parseTrack(json.dump(), "");
  EXPECT_EQ(source.format, TrackFormat::PitwallJson);
  ASSERT_EQ(source.points.size(), 40u);
  EXPECT_DOUBLE_EQ(source.points[3].w_left, 2.5);
  EXPECT_EQ(toString(source.format), "pitwall_json");
}

TEST(TrackFormat, ConeCsvInAnyOrderWithoutHeader) {
  std::vector<std::string> rows;
  for (int i = 0; i < 30; ++i) {
    const double t = 2.0 * M_PI * i / 30.0;
    rows.push_back("blue," + std::to_string(20.0 * std::cos(t)) + "," +
                   std::to_string(10.0 * std::sin(t)) + ",0,0,0,0");
    rows.push_back("yellow," + std::to_string(23.5 * std::cos(t)) + "," +
                   std::to_string(13.5 * std::sin(t)) + ",0,0,0,0");
  }
  rows.push_back("big_orange,21.7,-0.5,0,0,0,0");
  rows.push_back("big_orange,21.7,0.5,0,0,0,0");
  std::string ordered;
  for (const auto& row : rows) ordered += row + "\n";
  std::shuffle(rows.begin(), rows.end(), std::mt19937(3));
  std::string shuffled;
  for (const auto& row : rows) shuffled += row + "\r\n";
  const TrackSource a = parseTrack(ordered, "a.csv");
  const TrackSource b = parseTrack(shuffled, "b.csv");
  EXPECT_EQ(b.format, TrackFormat::ConeCsv);
  EXPECT_TRUE(b.from_cones);
  const Track ta = Track::fromSource(a), tb = Track::fromSource(b);
  EXPECT_NEAR(ta.length(), tb.length(), 1e-3 * ta.length());
  // Start line at the big orange cones, blue (inside) on the left: counter-clockwise.
  EXPECT_NEAR(tb.position(0.0).x(), 21.75, 0.3);
  EXPECT_NEAR(tb.position(0.0).y(), 0.0, 0.3);
  EXPECT_NEAR(tb.heading(0.0), M_PI / 2.0, 0.05);
  EXPECT_NEAR(tb.widthLeft(0.0) + tb.widthRight(0.0), 3.5, 0.25);
}

TEST(TrackFormat, FssimYamlLeftIsPlusY) {
  // Clockwise ring in fssim terms: start at the origin heading +x, cones_left at +y (outside).
  std::string yaml = "cones_left:\n";
  std::string right = "cones_right:\n";
  for (int i = 0; i < 30; ++i) {
    const double t = -2.0 * M_PI * i / 30.0;
    yaml += "- [" + std::to_string(22.0 * std::sin(t)) + ", " +
            std::to_string(22.0 * std::cos(t) - 20.0) + "]\n";
    right += "- [" + std::to_string(18.0 * std::sin(t)) + ", " +
             std::to_string(18.0 * std::cos(t) - 20.0) + "]\n";
  }
  yaml += right + "cones_orange: []\nstarting_pose_front_wing: [0.0, 0.0, 0.0]\n";
  const TrackSource source = parseTrack(yaml, "ring.yaml");
  EXPECT_EQ(source.format, TrackFormat::FssimYaml);
  const Track track = Track::fromSource(source);
  EXPECT_NEAR(track.position(0.0).norm(), 0.0, 0.3);
  EXPECT_NEAR(track.heading(0.0), 0.0, 0.05);
  EXPECT_LT(track.curvature(0.0), 0.0);  // right-hand ring
}

}  // namespace
}  // namespace pitwall
