#include <cmath>

#include <nlohmann/json.hpp>

#include "solver/json/json_depth.hpp"
#include "solver/track/closed_polyline.hpp"
#include "solver/track/format_parsers.hpp"
#include "solver/track/segment_grid.hpp"
#include "solver/track/track_error.hpp"
#include "solver/track/track_limits.hpp"

// Both JSON formats: alexliniger/MPCC and our own Pitwall JSON.
namespace pitwall {
namespace {

nlohmann::json parseJson(std::string_view content) {
  try {
    return parseJsonWithinDepth(content);
  } catch (const JsonTooDeep& e) {
    throw TrackError("parse_error", e.what(), e.where().line);
  } catch (const nlohmann::json::parse_error& e) {
    throw TrackError("parse_error", std::string("invalid JSON: ") + e.what());
  }
}

std::vector<double> numberArray(const nlohmann::json& root, const char* key) {
  const auto it = root.find(key);
  if (it == root.end()) throw TrackError("parse_error", std::string("missing key \"") + key + "\"");
  if (!it->is_array()) {
    throw TrackError("parse_error", std::string("key \"") + key +
                                        "\" must be an array of numbers, got " + it->type_name());
  }
  checkPointCount(std::string("\"") + key + "\"", it->size());
  std::vector<double> values;
  values.reserve(it->size());
  for (std::size_t i = 0; i < it->size(); ++i) {
    const nlohmann::json& value = (*it)[i];
    if (!value.is_number()) {
      throw TrackError("parse_error",
                       std::string("\"") + key + "\"[" + std::to_string(i) +
                           "] must be a number, got " + value.type_name() + " " + value.dump(),
                       std::nullopt, static_cast<int>(i));
    }
    if (!std::isfinite(value.get<double>()) || std::abs(value.get<double>()) > kMaxCoordinate) {
      throw TrackError("implausible_units",
                       std::string("\"") + key + "\"[" + std::to_string(i) + "] = " + value.dump() +
                           " is not a finite number within ±10^6 m",
                       std::nullopt, static_cast<int>(i));
    }
    values.push_back(value.get<double>());
  }
  return values;
}

void requireSameLength(const std::vector<double>& a, const char* key_a,
                       const std::vector<double>& b, const char* key_b) {
  if (a.size() != b.size()) {
    throw TrackError("parse_error", std::string("arrays \"") + key_b + "\" (" +
                                        std::to_string(b.size()) + " values) and \"" + key_a +
                                        "\" (" + std::to_string(a.size()) +
                                        " values) must have the same length");
  }
}

Loop makeLoop(const std::vector<double>& x, const std::vector<double>& y) {
  Loop loop;
  for (std::size_t i = 0; i < x.size(); ++i) loop.emplace_back(x[i], y[i]);
  return loop;
}

}  // namespace

TrackSource parseMpccJson(std::string_view content) {
  const nlohmann::json root = parseJson(content);
  if (!root.is_object()) throw TrackError("parse_error", "the JSON document is not an object");
  const auto x = numberArray(root, "X"), y = numberArray(root, "Y");
  const auto xi = numberArray(root, "X_i"), yi = numberArray(root, "Y_i");
  const auto xo = numberArray(root, "X_o"), yo = numberArray(root, "Y_o");
  requireSameLength(x, "X", y, "Y");
  requireSameLength(xi, "X_i", yi, "Y_i");
  requireSameLength(xo, "X_o", yo, "Y_o");
  if (x.size() < 3 || xi.size() < 3 || xo.size() < 3) {
    throw TrackError("too_few_points", "X/Y, X_i/Y_i and X_o/Y_o need at least 3 points each");
  }
  const Loop center = makeLoop(x, y);
  const Loop inner = makeLoop(xi, yi);
  const Loop outer = makeLoop(xo, yo);
  TrackSource source{TrackFormat::MpccJson, {}, {}, false, 0.0};
  const SegmentGrid inner_grid(inner);
  const SegmentGrid outer_grid(outer);
  const std::size_t n = center.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = center[i];
    const Eigen::Vector2d tangent = center[(i + 1) % n] - center[(i + n - 1) % n];
    const PolylinePoint to_inner = inner_grid.closest(p);
    const PolylinePoint to_outer = outer_grid.closest(p);
    const auto side = [&](const Eigen::Vector2d& q) {
      const Eigen::Vector2d d = q - p;
      return tangent.x() * d.y() - tangent.y() * d.x();  // > 0: q is on the left
    };
    const double inner_side = side(to_inner.point);
    const double outer_side = side(to_outer.point);
    if ((inner_side > 0.0) == (outer_side > 0.0)) {
      throw TrackError("cones_unpaired",
                       "centre point " + std::to_string(i) + " at (" + std::to_string(p.x()) +
                           ", " + std::to_string(p.y()) +
                           ") has the inner and the outer boundary on the same side",
                       std::nullopt, static_cast<int>(i));
    }
    const bool inner_left = inner_side > 0.0;
    source.points.push_back({p.x(), p.y(), inner_left ? to_outer.distance : to_inner.distance,
                             inner_left ? to_inner.distance : to_outer.distance});
  }
  return source;
}

TrackSource parsePitwallJson(std::string_view content) {
  const nlohmann::json root = parseJson(content);
  if (!root.is_object()) throw TrackError("parse_error", "the JSON document is not an object");
  const auto x = numberArray(root, "x"), y = numberArray(root, "y");
  const auto w_right = numberArray(root, "w_right"), w_left = numberArray(root, "w_left");
  requireSameLength(x, "x", y, "y");
  requireSameLength(x, "x", w_right, "w_right");
  requireSameLength(x, "x", w_left, "w_left");
  TrackSource source{TrackFormat::PitwallJson, {}, {}, false, 0.0};
  for (std::size_t i = 0; i < x.size(); ++i)
    source.points.push_back({x[i], y[i], w_right[i], w_left[i]});
  return source;
}

}  // namespace pitwall
