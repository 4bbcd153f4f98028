// Geometry of the smoothed reference path: curvature, continuity, Frenet round trips.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "solver/track/periodic_spline.hpp"
#include "solver/track/track.hpp"
#include "synthetic_tracks.hpp"

namespace pitwall {
namespace {

TEST(TrackGeometry, CleanCircleHasCurvatureOneOverR) {
  const double radius = 20.0;
  const Track track = Track::fromCenterline(test::circle(radius, 80, 3.0, 3.0));
  EXPECT_NEAR(track.length(), 2.0 * M_PI * radius, 0.005 * 2.0 * M_PI * radius);
  for (double s = 0.0; s < track.length(); s += 0.37) {
    ASSERT_NEAR(track.curvature(s), 1.0 / radius, 0.01 / radius) << "s = " << s;
    ASSERT_NEAR(track.widthLeft(s), 3.0, 0.01);
    ASSERT_NEAR(track.widthRight(s), 3.0, 0.01);
  }
  EXPECT_NEAR(track.heading(0.0), M_PI / 2.0, 1e-3);  // starts at (R, 0), counter-clockwise
}

TEST(TrackGeometry, NoisyCircleHasCurvatureOneOverR) {
  // 2 cm GPS-like noise at 2 m spacing: a 40 m cut-off keeps the circle and removes the noise.
  const double radius = 50.0;
  TrackOptions options;
  options.smoothing_wavelength_m = 40.0;
  const Track track = Track::fromCenterline(test::circle(radius, 157, 4.0, 4.0, 0.02), options);
  for (double s = 0.0; s < track.length(); s += 0.5) {
    ASSERT_NEAR(track.curvature(s), 1.0 / radius, 0.015 / radius) << "s = " << s;
  }
}

TEST(TrackGeometry, TightHairpinIsNotFlattened) {
  // FS hairpin: R = 4.5 m, sampled every metre, default smoothing.
  const double radius = 4.5;
  const Track track = Track::fromCenterline(test::stadium(30.0, radius, 1.0, 1.5));
  EXPECT_GT(track.maxAbsCurvature(), 0.93 / radius);
  EXPECT_LT(track.maxAbsCurvature(), 1.07 / radius);
  EXPECT_NEAR(track.curvature(15.0), 0.0, 2e-3);  // middle of the first straight
}

TEST(TrackGeometry, CurvatureIsContinuousAcrossTheStartLine) {
  // Ellipse starting at its sharpest point, where a non-periodic fit would show a jump.
  std::vector<CenterlinePoint> points;
  for (int i = 0; i < 200; ++i) {
    const double t = 2.0 * M_PI * i / 200.0;
    points.push_back({60.0 * std::cos(t), 30.0 * std::sin(t), 3.0, 3.0});
  }
  const Track track = Track::fromCenterline(points);
  const double L = track.length();
  EXPECT_NEAR(track.curvature(L - 1e-9), track.curvature(0.0), 1e-6);
  EXPECT_NEAR(track.curvature(-0.05), track.curvature(0.05), 1e-4);
  EXPECT_NEAR(track.curvature(0.0), 60.0 / (30.0 * 30.0), 0.03 * 60.0 / 900.0);
  EXPECT_NEAR((track.position(L) - track.position(0.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((track.position(-3.0) - track.position(L - 3.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(track.widthLeft(-0.1), track.widthLeft(L - 0.1), 1e-12);
}

// Largest jump of dkappa/ds across a node of curvature(s), relative to the largest |dkappa/ds|.
template <class Curvature>
double curvatureSlopeJump(const Track& track, Curvature curvature) {
  const double e = 1e-5 * track.nodeSpacing();
  double jump = 0.0, slope = 0.0;
  for (double s : track.nodeS()) {
    const double left = (curvature(s - e) - curvature(s - 2 * e)) / e;
    const double right = (curvature(s + 2 * e) - curvature(s + e)) / e;
    jump = std::max(jump, std::abs(right - left));
    slope = std::max({slope, std::abs(left), std::abs(right)});
  }
  return jump / slope;
}

TEST(TrackGeometry, CurvatureSlopeIsContinuousAtEveryNode) {
  // A race line at n from the centre line bends by about n n' dkappa/ds / (1 - n kappa)^3 more
  // than the line itself: a jump of dkappa/ds at a node is a kink in the line's curvature
  // (Austin's hairpin, n kappa = 0.75: 52% of the grip), which no LTO interpolant follows.
  std::vector<CenterlinePoint> points;
  for (int i = 0; i < 90; ++i) {
    const double t = 2.0 * M_PI * i / 90.0;
    points.push_back({40.0 * std::cos(t), 12.0 * std::sin(t), 2.0, 2.0});
  }
  const Track track = Track::fromCenterline(points);
  const double quintic = curvatureSlopeJump(track, [&](double s) { return track.curvature(s); });
  EXPECT_LT(quintic, 1e-3);
  // A cubic spline through the same nodes, for scale: its dkappa/ds jumps at each of them.
  const PeriodicCubicSpline x(track.nodeX(), track.nodeSpacing());
  const PeriodicCubicSpline y(track.nodeY(), track.nodeSpacing());
  const double cubic = curvatureSlopeJump(track, [&](double s) {
    const auto a = x.evaluate(s), b = y.evaluate(s);
    return (a.first * b.second - b.first * a.second) / std::pow(std::hypot(a.first, b.first), 3);
  });
  EXPECT_GT(cubic, 100 * quintic) << "cubic " << cubic << " quintic " << quintic;
  EXPECT_GT(cubic, 0.1);
}

TEST(TrackGeometry, ProjectInvertsToCartesian) {
  const Track track = Track::fromCenterline(test::stadium(40.0, 8.0, 1.3, 3.0));
  std::mt19937 random(7);
  std::uniform_real_distribution<double> along(0.0, track.length());
  std::uniform_real_distribution<double> across(-0.9, 0.9);
  for (int i = 0; i < 500; ++i) {
    const double s = along(random);
    const double n =
        across(random) * (across(random) > 0 ? track.widthLeft(s) : track.widthRight(s));
    const Eigen::Vector2d p = track.toCartesian(s, n);
    for (const Track::Frenet f : {track.project(p), track.project(p, s + 2.0, 10.0)}) {
      double ds = std::remainder(f.s - s, track.length());
      ASSERT_NEAR(ds, 0.0, 1e-6) << "s = " << s << " n = " << n;
      ASSERT_NEAR(f.n, n, 1e-6) << "s = " << s << " n = " << n;
      ASSERT_NEAR((track.toCartesian(f.s, f.n) - p).norm(), 0.0, 1e-6);
    }
  }
}

TEST(TrackGeometry, LocalProjectionWrapsAroundTheStart) {
  const Track track = Track::fromCenterline(test::circle(30.0, 120, 3.0, 3.0));
  const Eigen::Vector2d p = track.toCartesian(track.length() - 0.5, 1.0);
  const Track::Frenet f = track.project(p, 0.3, 5.0);
  EXPECT_NEAR(f.s, track.length() - 0.5, 1e-6);
  EXPECT_NEAR(f.n, 1.0, 1e-6);
}

TEST(TrackGeometry, WidthsFollowTheSmoothedPath) {
  // Jittered centre points with widths measured from each jittered point: the edges are a clean
  // circle pair, so after smoothing N_L + N_R stays 6 m and N_L ~ 3 m.
  std::vector<CenterlinePoint> points;
  for (int i = 0; i < 150; ++i) {
    const double t = 2.0 * M_PI * i / 150.0;
    const double offset = (i % 2 == 0 ? 0.2 : -0.2);  // radial jitter, outward positive
    const double r = 40.0 + offset;
    // Left is inside for a counter-clockwise circle: moving out makes the left edge farther.
    points.push_back({r * std::cos(t), r * std::sin(t), 3.0 - offset, 3.0 + offset});
  }
  const Track track = Track::fromCenterline(points);
  for (double s = 0.0; s < track.length(); s += 1.0) {
    ASSERT_NEAR(track.widthLeft(s) + track.widthRight(s), 6.0, 0.02);
    ASSERT_NEAR(track.widthLeft(s), 3.0, 0.05);
  }
}

}  // namespace
}  // namespace pitwall
