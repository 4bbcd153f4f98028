// Bad inputs are rejected with the right code, and the message says what and where.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "solver/track/track.hpp"
#include "solver/track/track_error.hpp"
#include "synthetic_tracks.hpp"

namespace pitwall {
namespace {

// Runs `action`, expects a TrackError with `code` whose message contains `fragment`.
TrackError expectTrackError(const std::function<void()>& action, const std::string& code,
                            const std::string& fragment) {
  try {
    action();
  } catch (const TrackError& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    return e;
  }
  ADD_FAILURE() << "no TrackError, expected " << code;
  return TrackError("none", "");
}

Track buildFromText(const std::string& text, const std::string& name = "upload.csv") {
  return Track::fromSource(parseTrack(text, name));
}

TEST(TrackValidation, NanNamesTheLine) {
  auto points = test::circle(30.0, 40, 3.0, 3.0);
  std::string csv = test::toCsv(points);
  // Line 1 is the header, so point 4 is on line 6.
  const std::size_t start = [&] {
    std::size_t pos = 0;
    for (int line = 1; line < 6; ++line) pos = csv.find('\n', pos) + 1;
    return pos;
  }();
  csv.replace(start, csv.find(',', start) - start, "nan");
  const TrackError e = expectTrackError([&] { buildFromText(csv); }, "not_finite", "line 6");
  EXPECT_EQ(e.line(), 6);
  EXPECT_EQ(e.index(), 4);
}

TEST(TrackValidation, AHugeBadFieldIsQuotedShortly) {
  // One 15 MB line: the message quotes 60 characters of it, not all of it.
  const std::string line(15 << 20, 'z');
  try {
    parseTrack(line, "t.csv");
    FAIL() << "no TrackError";
  } catch (const TrackError& e) {
    EXPECT_EQ(e.code(), "unknown_format");
    const std::string what = e.what();
    EXPECT_LT(what.size(), 300u);
    EXPECT_NE(what.find("'" + std::string(60, 'z') + "...' (15728640 characters)"),
              std::string::npos)
        << what;
  }
  const std::string csv =
      "# x_m,y_m,w_tr_right_m,w_tr_left_m\n0,0,3,3\n1," + std::string(1 << 20, '9') + "x,3,3\n";
  const TrackError e = expectTrackError([&] { parseTrack(csv, "t.csv"); }, "parse_error",
                                        "line 3, column 2 (y): '999");
  EXPECT_LT(std::string(e.what()).size(), 300u);
}

TEST(TrackValidation, BadNumberNamesLineAndColumn) {
  const std::string csv = "# x_m,y_m,w_tr_right_m,w_tr_left_m\n0,0,3,3\n1,0,3,3\n2,abc,3,3\n";
  const TrackError e = expectTrackError([&] { parseTrack(csv, "t.csv"); }, "parse_error",
                                        "line 4, column 2 (y): 'abc' is not a number");
  EXPECT_EQ(e.line(), 4);
  expectTrackError([&] { parseTrack("x,y,right_width,left_width\n1,2,3\n", "t.csv"); },
                   "parse_error", "line 2");
}

TEST(TrackValidation, DuplicatePointIsRejected) {
  auto points = test::circle(30.0, 40, 3.0, 3.0);
  points.insert(points.begin() + 11, points[10]);
  const TrackError e = expectTrackError([&] { buildFromText(test::toCsv(points)); },
                                        "duplicate_point", "point 11 (line 13)");
  EXPECT_EQ(e.line(), 13);
}

TEST(TrackValidation, OpenPolylineIsRejected) {
  auto points = test::circle(30.0, 40, 3.0, 3.0);
  points.resize(25);  // 225 degrees of the circle
  expectTrackError([&] { Track::fromCenterline(points); }, "not_closed", "last point is");
}

TEST(TrackValidation, FigureEightIsRejected) {
  std::vector<CenterlinePoint> points;
  for (int i = 0; i < 120; ++i) {
    const double t = 2.0 * M_PI * i / 120.0;
    points.push_back({50.0 * std::sin(t), 25.0 * std::sin(2.0 * t), 2.0, 2.0});
  }
  const TrackError e = expectTrackError([&] { Track::fromCenterline(points); }, "self_intersecting",
                                        "crosses segment");
  EXPECT_EQ(e.index(), 0);  // the loop passes through its own first vertex at the origin
  // Off-vertex crossing: sample at half steps so the crossing lies inside two segments.
  for (int i = 0; i < 120; ++i) {
    const double t = 2.0 * M_PI * (i + 0.5) / 120.0;
    points[static_cast<std::size_t>(i)] = {50.0 * std::sin(t), 25.0 * std::sin(2.0 * t), 2.0, 2.0};
  }
  expectTrackError([&] { Track::fromCenterline(points); }, "self_intersecting", "at (");
}

TEST(TrackValidation, TightCornerWithWideTrackIsRejected) {
  // R = 5 m with 8 m to the inside: the normals cross half way to the edge.
  expectTrackError([] { Track::fromCenterline(test::circle(5.0, 40, 2.0, 8.0)); }, "normals_cross",
                   "left half-width");
  // A small overlap is clipped by default, and rejected when asked to be strict.
  const Track clipped = Track::fromCenterline(test::circle(10.0, 60, 2.0, 10.5));
  EXPECT_GT(clipped.clippedNodes(), 0u);
  EXPECT_NEAR(clipped.widthLeft(3.0), 9.5, 0.05);
  TrackOptions strict;
  strict.max_normal_overlap = 1.0;
  expectTrackError([&] { Track::fromCenterline(test::circle(10.0, 60, 2.0, 10.5), strict); },
                   "normals_cross", "s = ");
}

TEST(TrackValidation, TooNarrowForTheCarNamesThePlace) {
  const Track track = Track::fromCenterline(test::circle(30.0, 60, 0.6, 0.6));
  EXPECT_NO_THROW(checkTrackFitsCar(track, 1.1));
  expectTrackError([&] { checkTrackFitsCar(track, 1.5); }, "too_narrow", "at s = ");
}

TEST(TrackValidation, TrackInKilometresLooksLikeWrongUnits) {
  expectTrackError([] { Track::fromCenterline(test::circle(0.5, 40, 0.004, 0.004)); },
                   "implausible_units", "expected metres");
  expectTrackError([] { Track::fromCenterline(test::circle(300.0, 40, 150.0, 150.0)); },
                   "implausible_units", "expected metres");
}

TEST(TrackValidation, TooFewPointsAndBadWidths) {
  expectTrackError([] { Track::fromCenterline(test::circle(30.0, 6, 3.0, 3.0)); }, "too_few_points",
                   "6 points");
  auto points = test::circle(30.0, 40, 3.0, 3.0);
  points[7].w_left = -1.0;
  const TrackError e =
      expectTrackError([&] { Track::fromCenterline(points); }, "bad_width", "point 7");
  EXPECT_EQ(e.index(), 7);
}

TEST(TrackValidation, UnequalJsonArraysNameTheKey) {
  const std::string json =
      R"({"x": [0, 1, 2], "y": [0, 1, 2], "w_right": [1, 1, 1], "w_left": [1, 1]})";
  expectTrackError([&] { parseTrack(json, "t.json"); }, "parse_error", "\"w_left\"");
  expectTrackError([] { parseTrack(R"({"x": "0,1", "y": [], "w_right": [], "w_left": []})", ""); },
                   "parse_error", "\"x\" must be an array");
  expectTrackError(
      [] {
        parseTrack(R"({"x": [0, "a"], "y": [0, 1], "w_right": [1, 1], "w_left": [1, 1]})", "");
      },
      "parse_error", "\"x\"[1]");
  expectTrackError([] { parseTrack(R"({"x": [0, 1], "y": [0)", ""); }, "parse_error",
                   "invalid JSON");
}

std::string coneCircle(const char* tag, double radius, int count, double cx = 0.0) {
  std::string text;
  for (int i = 0; i < count; ++i) {
    const double t = 2.0 * M_PI * i / count;
    text += std::string(tag) + "," + std::to_string(cx + radius * std::cos(t)) + "," +
            std::to_string(radius * std::sin(t)) + ",0,0,0,0\n";
  }
  return text;
}

TEST(TrackValidation, UnpairedConesAreRejected) {
  const std::string header = "tag,x,y,direction,x_variance,y_variance,xy_covariance\n";
  // Counter-clockwise ring: blue inside on the left.
  EXPECT_NO_THROW(
      buildFromText(header + coneCircle("blue", 15.0, 24) + coneCircle("yellow", 18.0, 28)));
  expectTrackError([&] { parseTrack(header + coneCircle("blue", 15.0, 24), "c.csv"); },
                   "cones_unpaired", "only 0 yellow (right) cones");
  expectTrackError(
      [&] {
        parseTrack(header + coneCircle("blue", 15.0, 24) + coneCircle("yellow", 18.0, 2), "c.csv");
      },
      "cones_unpaired", "only 2 yellow");
  expectTrackError(
      [&] {
        parseTrack(header + coneCircle("blue", 15.0, 24) + coneCircle("yellow", 15.0, 24, 6.0),
                   "c.csv");
      },
      "cones_unpaired", "crosses");
  // One blue cone far out inside the island: no yellow line anywhere near it.
  std::string lonely = header + coneCircle("blue", 15.0, 24) + coneCircle("yellow", 18.0, 28) +
                       coneCircle("blue", 40.0, 24);
  expectTrackError([&] { parseTrack(lonely, "c.csv"); }, "cones_unpaired", "blue (left) cone #");
}

TEST(TrackValidation, UnknownFormatIsRejected) {
  expectTrackError([] { parseTrack("hello world\n", "x.txt"); }, "unknown_format", "line 1");
  expectTrackError([] { parseTrack("   \n", "x.txt"); }, "unknown_format", "empty");
  expectTrackError([] { parseTrack("1,2\n3,4\n", "x.txt"); }, "unknown_format", "2 columns");
}

}  // namespace
}  // namespace pitwall
