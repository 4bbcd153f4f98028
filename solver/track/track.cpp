#include "solver/track/track.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/track/centerline_validation.hpp"
#include "solver/track/closed_polyline.hpp"
#include "solver/track/loop_crossing.hpp"
#include "solver/track/periodic_coordinate.hpp"
#include "solver/track/periodic_smoother.hpp"
#include "solver/track/track_error.hpp"

namespace pitwall {
namespace {

double median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2),
                   values.end());
  return values[values.size() / 2];
}

// Arc length of a parametric curve between two parameters, 5-point Gauss-Legendre (exact for
// the polynomial speed of a cubic to far below the spline's own error).
template <typename Speed>
double arcLength(const Speed& speed, double u0, double u1) {
  static constexpr double kNodes[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                       0.5384693101056831, 0.9061798459386640};
  static constexpr double kWeights[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                         0.4786286704993665, 0.2369268850561891};
  const double half = 0.5 * (u1 - u0), mid = 0.5 * (u0 + u1);
  double total = 0.0;
  for (int i = 0; i < 5; ++i) total += kWeights[i] * speed(mid + half * kNodes[i]);
  return total * half;
}

}  // namespace

Track Track::fromCenterline(const std::vector<CenterlinePoint>& points,
                            const TrackOptions& options) {
  return build(points, {}, options);
}

Track Track::fromSource(const TrackSource& source, const TrackOptions& options) {
  TrackOptions effective = options;
  if (effective.smoothing_wavelength_m <= 0.0) {
    effective.smoothing_wavelength_m = source.smoothing_wavelength_hint_m;
  }
  return build(source.points, source.source_lines, effective);
}

Track Track::build(const std::vector<CenterlinePoint>& points, const std::vector<int>& lines,
                   const TrackOptions& options) {
  validateCenterline(points, lines);
  const std::size_t n = points.size();
  Loop raw;
  std::vector<Eigen::Vector2d> raw_widths;  // (left, right)
  for (const CenterlinePoint& p : points) {
    raw.emplace_back(p.x, p.y);
    raw_widths.emplace_back(p.w_left, p.w_right);
  }
  std::vector<double> spacing(n);
  for (std::size_t i = 0; i < n; ++i) spacing[i] = (raw[(i + 1) % n] - raw[i]).norm();
  const double input_spacing = median(spacing);

  const double target_spacing = options.node_spacing_m > 0.0
                                    ? options.node_spacing_m
                                    : std::clamp(0.5 * input_spacing, 0.25, 1.0);
  const double wavelength = options.smoothing_wavelength_m > 0.0
                                ? options.smoothing_wavelength_m
                                : std::max(4.0 * input_spacing, 10.0);
  return buildSmoothed(raw, raw_widths, target_spacing, wavelength, options.max_normal_overlap);
}

Track Track::buildSmoothed(const std::vector<Eigen::Vector2d>& raw,
                           const std::vector<Eigen::Vector2d>& raw_widths, double target_spacing,
                           double wavelength, double max_normal_overlap) {
  Track track;
  track.smoothing_wavelength_ = wavelength;

  // 1. Uniform resampling of the raw polyline, so the smoothing acts per metre, not per point.
  const double raw_length = perimeter(raw);
  const std::size_t count =
      std::max<std::size_t>(16, static_cast<std::size_t>(std::lround(raw_length / target_spacing)));
  Loop samples;
  std::vector<Eigen::Vector2d> sample_widths;
  resampleLoopWithValues(raw, raw_widths, count, samples, sample_widths);
  const double du = raw_length / static_cast<double>(count);

  // 2. Periodic penalised least squares, then an interpolating periodic spline through it.
  const Loop smoothed = smoothClosedCurve(samples, du, track.smoothing_wavelength_);
  std::vector<double> xs(count), ys(count);
  for (std::size_t j = 0; j < count; ++j) {
    xs[j] = smoothed[j].x();
    ys[j] = smoothed[j].y();
  }
  const PeriodicQuinticSpline xu(xs, du), yu(ys, du);
  const auto speed = [&](double u) {
    return std::hypot(xu.evaluate(u).first, yu.evaluate(u).first);
  };

  // 3. Re-parametrise by arc length: uniform nodes in s, spline through them.
  std::vector<double> sample_s(count + 1, 0.0);
  for (std::size_t j = 0; j < count; ++j) {
    const double u0 = static_cast<double>(j) * du;
    sample_s[j + 1] = sample_s[j] + arcLength(speed, u0, u0 + du);
  }
  track.length_ = sample_s[count];
  const std::size_t nodes = std::max<std::size_t>(
      16, static_cast<std::size_t>(std::lround(track.length_ / target_spacing)));
  track.spacing_ = track.length_ / static_cast<double>(nodes);
  track.node_s_.resize(nodes);
  track.node_x_.resize(nodes);
  track.node_y_.resize(nodes);
  std::size_t j = 0;
  for (std::size_t k = 0; k < nodes; ++k) {
    const double s = static_cast<double>(k) * track.spacing_;
    while (j + 1 < count && sample_s[j + 1] <= s) ++j;
    const double u0 = static_cast<double>(j) * du;
    double u = u0 + du * (s - sample_s[j]) / (sample_s[j + 1] - sample_s[j]);
    for (int iteration = 0; iteration < 4; ++iteration) {
      u -= (sample_s[j] + arcLength(speed, u0, u) - s) / speed(u);
    }
    track.node_s_[k] = s;
    track.node_x_[k] = xu.value(u);
    track.node_y_[k] = yu.value(u);
  }
  track.x_ = PeriodicQuinticSpline(track.node_x_, track.spacing_);
  track.y_ = PeriodicQuinticSpline(track.node_y_, track.spacing_);
  track.node_heading_.resize(nodes);
  track.node_curvature_.resize(nodes);
  for (std::size_t k = 0; k < nodes; ++k) {
    track.node_heading_[k] = track.heading(track.node_s_[k]);
    track.node_curvature_[k] = track.curvature(track.node_s_[k]);
    track.max_abs_curvature_ =
        std::max(track.max_abs_curvature_, std::abs(track.node_curvature_[k]));
  }

  sample_s.pop_back();
  track.assignWidths(samples, sample_widths, sample_s,
                     std::max(track.smoothing_wavelength_, 5.0 * track.spacing_));
  track.clipInnerWidths(max_normal_overlap);

  Loop path;
  for (std::size_t k = 0; k < nodes; ++k) path.emplace_back(track.node_x_[k], track.node_y_[k]);
  if (const auto crossing = findSelfCrossing(path)) {
    throw TrackError("self_intersecting",
                     "the smoothed centre line crosses itself at " +
                         formatPosition(crossing->position.x(), crossing->position.y()) +
                         " (s = " + std::to_string(track.node_s_[crossing->first_segment]) +
                         " m and s = " + std::to_string(track.node_s_[crossing->second_segment]) +
                         " m)");
  }
  return track;
}

void Track::assignWidths(const std::vector<Eigen::Vector2d>& samples,
                         const std::vector<Eigen::Vector2d>& sample_widths,
                         const std::vector<double>& sample_s, double window) {
  // The edges stay fixed in the plane; only the reference moved. An input point that lies n to
  // the left of the smoothed path (the centre moved by e = -n) has its left edge at n + w_left
  // and its right edge at w_right - n from the path.
  struct Entry {
    double s, left, right;
  };
  std::vector<Entry> entries;
  entries.reserve(samples.size() + 2);
  for (std::size_t j = 0; j < samples.size(); ++j) {
    const Frenet f = project(samples[j], sample_s[j], window);
    entries.push_back({f.s, sample_widths[j].x() + f.n, sample_widths[j].y() - f.n});
  }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& a, const Entry& b) { return a.s < b.s; });
  const Entry first = entries.front(), last = entries.back();
  entries.insert(entries.begin(), {last.s - length_, last.left, last.right});
  entries.push_back({first.s + length_, first.left, first.right});

  const std::size_t nodes = node_s_.size();
  node_width_left_.resize(nodes);
  node_width_right_.resize(nodes);
  std::size_t e = 0;
  for (std::size_t k = 0; k < nodes; ++k) {
    const double s = node_s_[k];
    while (e + 2 < entries.size() && entries[e + 1].s <= s) ++e;
    const Entry& a = entries[e];
    const Entry& b = entries[e + 1];
    const double t = b.s > a.s ? std::clamp((s - a.s) / (b.s - a.s), 0.0, 1.0) : 0.0;
    node_width_left_[k] = a.left + t * (b.left - a.left);
    node_width_right_[k] = a.right + t * (b.right - a.right);
    if (node_width_left_[k] <= 0.0 || node_width_right_[k] <= 0.0) {
      throw TrackError("bad_width",
                       "after smoothing, the reference path at s = " + std::to_string(s) + " m " +
                           formatPosition(node_x_[k], node_y_[k]) +
                           " lies outside the track (left width " +
                           std::to_string(node_width_left_[k]) + " m, right width " +
                           std::to_string(node_width_right_[k]) + " m)",
                       std::nullopt, static_cast<int>(k));
    }
  }
}

void Track::clipInnerWidths(double max_normal_overlap) {
  // Clipped inner widths keep this margin to the centre of curvature.
  constexpr double kClipRatio = 0.95;
  clipped_nodes_ = 0;
  for (std::size_t k = 0; k < node_s_.size(); ++k) {
    const double kappa = node_curvature_[k];
    const bool left_turn = kappa > 0.0;
    double& inner = left_turn ? node_width_left_[k] : node_width_right_[k];
    const double ratio = inner * std::abs(kappa);
    if (ratio > max_normal_overlap || (ratio >= 1.0 && max_normal_overlap <= 1.0)) {
      throw TrackError(
          "normals_cross",
          "at s = " + std::to_string(node_s_[k]) + " m " + formatPosition(node_x_[k], node_y_[k]) +
              " the " + (left_turn ? "left" : "right") + " half-width " + std::to_string(inner) +
              " m exceeds the corner radius 1/|kappa| = " + std::to_string(1.0 / std::abs(kappa)) +
              " m on the inside of a " + (left_turn ? "left" : "right") +
              " turn: the track normals cross (track too wide for that corner, or a kink)",
          std::nullopt, static_cast<int>(k));
    }
    if (ratio > kClipRatio) {
      inner = kClipRatio / std::abs(kappa);
      ++clipped_nodes_;
    }
  }
  width_left_ = PeriodicCubicSpline(node_width_left_, spacing_);
  width_right_ = PeriodicCubicSpline(node_width_right_, spacing_);
  min_width_ = std::numeric_limits<double>::infinity();
  max_width_ = 0.0;
  for (std::size_t k = 0; k < node_s_.size(); ++k) {
    const double width = node_width_left_[k] + node_width_right_[k];
    min_width_ = std::min(min_width_, width);
    max_width_ = std::max(max_width_, width);
  }
}

Eigen::Vector2d Track::position(double s) const {
  return {x_.value(s), y_.value(s)};
}

double Track::heading(double s) const {
  return std::atan2(y_.evaluate(s).first, x_.evaluate(s).first);
}

double Track::curvature(double s) const {
  const PeriodicQuinticSpline::Sample x = x_.evaluate(s), y = y_.evaluate(s);
  const double speed_sq = x.first * x.first + y.first * y.first;
  return (x.first * y.second - y.first * x.second) / (speed_sq * std::sqrt(speed_sq));
}

double Track::widthLeft(double s) const {
  return width_left_.value(s);
}
double Track::widthRight(double s) const {
  return width_right_.value(s);
}

Eigen::Vector2d Track::toCartesian(double s, double n) const {
  const PeriodicQuinticSpline::Sample x = x_.evaluate(s), y = y_.evaluate(s);
  const double speed = std::hypot(x.first, y.first);
  return {x.value - n * y.first / speed, y.value + n * x.first / speed};
}

Track::Frenet Track::project(const Eigen::Vector2d& p) const {
  std::size_t best = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < node_s_.size(); ++k) {
    const double dx = node_x_[k] - p.x(), dy = node_y_[k] - p.y();
    const double distance = dx * dx + dy * dy;
    if (distance < best_distance) {
      best_distance = distance;
      best = k;
    }
  }
  return refine(p, node_s_[best]);
}

Track::Frenet Track::project(const Eigen::Vector2d& p, double s_guess, double window) const {
  const long nodes = static_cast<long>(node_s_.size());
  const long reach = static_cast<long>(std::ceil(std::abs(window) / spacing_)) + 1;
  if (2 * reach + 1 >= nodes) return project(p);
  const long center = std::lround(wrapPeriodic(s_guess, length_) / spacing_);
  long best = center;
  double best_distance = std::numeric_limits<double>::infinity();
  for (long d = -reach; d <= reach; ++d) {
    const long k = ((center + d) % nodes + nodes) % nodes;
    const double dx = node_x_[static_cast<std::size_t>(k)] - p.x();
    const double dy = node_y_[static_cast<std::size_t>(k)] - p.y();
    const double distance = dx * dx + dy * dy;
    if (distance < best_distance) {
      best_distance = distance;
      best = k;
    }
  }
  return refine(p, node_s_[static_cast<std::size_t>(best)]);
}

Track::Frenet Track::refine(const Eigen::Vector2d& p, double s) const {
  // Newton on f(s) = (r(s) - p) . r'(s) = 0, steps limited to one node spacing.
  for (int iteration = 0; iteration < 30; ++iteration) {
    const PeriodicQuinticSpline::Sample x = x_.evaluate(s), y = y_.evaluate(s);
    const double dx = x.value - p.x(), dy = y.value - p.y();
    const double f = dx * x.first + dy * y.first;
    const double speed_sq = x.first * x.first + y.first * y.first;
    double df = speed_sq + dx * x.second + dy * y.second;
    if (df <= 0.1 * speed_sq) df = speed_sq;  // far on the outside of a bend: Gauss-Newton step
    const double step = std::clamp(-f / df, -spacing_, spacing_);
    s += step;
    if (std::abs(step) < 1e-12 * std::max(1.0, length_)) break;
  }
  s = wrapPeriodic(s, length_);
  const PeriodicQuinticSpline::Sample x = x_.evaluate(s), y = y_.evaluate(s);
  const double speed = std::hypot(x.first, y.first);
  const double n = ((p.x() - x.value) * -y.first + (p.y() - y.value) * x.first) / speed;
  return {s, n};
}

}  // namespace pitwall
