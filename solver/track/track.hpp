#pragma once

#include <vector>

#include <Eigen/Core>

#include "solver/track/periodic_quintic_spline.hpp"
#include "solver/track/periodic_spline.hpp"
#include "solver/track/track_source.hpp"

namespace pitwall {

struct TrackOptions {
  // Spacing of the arc-length nodes [m]. 0 = half the median input spacing, clamped to
  // [0.25, 1] m: fine enough for FS hairpins, a few thousand nodes for an F1 circuit.
  double node_spacing_m = 0.0;
  // Cut-off wavelength of the smoothing [m]: wiggles shorter than this are removed, features
  // longer pass (response 1/2 at the cut-off, sharp). 0 = max(4 x median input spacing, 10 m),
  // or the hint of a cone-derived source. A 180-degree hairpin of radius 4.5 m has a curvature
  // pulse of about 14 m and keeps its peak curvature within a few percent at 10 m.
  double smoothing_wavelength_m = 0.0;
  // Where the inner half-width N reaches the corner radius (N |kappa| >= 1) the normals cross and
  // the curvilinear frame breaks. Up to N |kappa| <= max_normal_overlap this is treated as an
  // artefact of the width data (TUM Shanghai's hairpin: 6.8 m half-width at R = 6.5 m) and the
  // inner width is clipped to 0.95 / |kappa| (see clippedNodes()); beyond it the track is
  // rejected with "normals_cross". 1.0 rejects every crossing.
  double max_normal_overlap = 1.25;
};

// A closed track: smooth reference path r(s) parametrised by arc length s in [0, L), periodic,
// with left/right widths relative to that path. s arguments may be any real number (they wrap).
// Evaluation is O(1) and allocation-free.
class Track {
 public:
  struct Frenet {
    double s;  // arc length of the closest path point, in [0, L)
    double n;  // signed lateral offset, positive to the left
  };

  // Validates, smooths and builds; throws TrackError (codes in docs/tracks.md).
  static Track fromCenterline(const std::vector<CenterlinePoint>& points,
                              const TrackOptions& options = {});
  // Same, with the file lines of the points for the error messages.
  static Track fromSource(const TrackSource& source, const TrackOptions& options = {});

  double length() const { return length_; }
  Eigen::Vector2d position(double s) const;
  double heading(double s) const;    // [rad] atan2 of the tangent
  double curvature(double s) const;  // [1/m] positive = left turn
  double widthLeft(double s) const;  // [m] from the path to the left edge
  double widthRight(double s) const;
  Eigen::Vector2d toCartesian(double s, double n) const;
  // Global closest point: O(number of nodes) coarse search, then Newton refinement.
  Frenet project(const Eigen::Vector2d& p) const;
  // Closest point with s within [s_guess - window, s_guess + window]: O(window / spacing).
  Frenet project(const Eigen::Vector2d& p, double s_guess, double window) const;

  double maxAbsCurvature() const { return max_abs_curvature_; }
  double minWidth() const { return min_width_; }  // min of N_L + N_R
  double maxWidth() const { return max_width_; }
  double nodeSpacing() const { return spacing_; }
  double smoothingWavelength() const { return smoothing_wavelength_; }
  // Nodes whose inner width was clipped to 0.95 / |kappa| (see TrackOptions::max_normal_overlap).
  std::size_t clippedNodes() const { return clipped_nodes_; }

  // The arc-length nodes (uniform spacing) and the values sampled there.
  const std::vector<double>& nodeS() const { return node_s_; }
  const std::vector<double>& nodeX() const { return node_x_; }
  const std::vector<double>& nodeY() const { return node_y_; }
  const std::vector<double>& nodeHeading() const { return node_heading_; }
  const std::vector<double>& nodeCurvature() const { return node_curvature_; }
  const std::vector<double>& nodeWidthLeft() const { return node_width_left_; }
  const std::vector<double>& nodeWidthRight() const { return node_width_right_; }

 private:
  Track() = default;
  static Track build(const std::vector<CenterlinePoint>& points, const std::vector<int>& lines,
                     const TrackOptions& options);
  static Track buildSmoothed(const std::vector<Eigen::Vector2d>& raw,
                             const std::vector<Eigen::Vector2d>& raw_widths, double target_spacing,
                             double wavelength, double max_normal_overlap);
  void assignWidths(const std::vector<Eigen::Vector2d>& samples,
                    const std::vector<Eigen::Vector2d>& sample_widths,
                    const std::vector<double>& sample_s, double window);
  void clipInnerWidths(double max_normal_overlap);
  Frenet refine(const Eigen::Vector2d& p, double s) const;

  // C4, so the centre line's curvature has a continuous derivative (periodic_quintic_spline.hpp).
  PeriodicQuinticSpline x_;
  PeriodicQuinticSpline y_;
  // The widths between nodes: C2, so a race line that rides an edge has
  // no kinks (with linear interpolation its curvature spiked at every node it passed).
  PeriodicCubicSpline width_left_;
  PeriodicCubicSpline width_right_;
  double length_ = 0.0;
  double spacing_ = 0.0;
  double smoothing_wavelength_ = 0.0;
  double max_abs_curvature_ = 0.0;
  double min_width_ = 0.0;
  double max_width_ = 0.0;
  std::size_t clipped_nodes_ = 0;
  std::vector<double> node_s_, node_x_, node_y_, node_heading_, node_curvature_;
  std::vector<double> node_width_left_, node_width_right_;
};

// Throws TrackError "too_narrow" naming s and x/y of the first node where the track
// (N_L + N_R) is narrower than car_width_m: the car with its edge margins (corridorWidth). Kept
// apart from the Track checks because the car is only known when a solve is set up. Defined in
// track_fit.cpp.
void checkTrackFitsCar(const Track& track, double car_width_m);

}  // namespace pitwall
