#include "solver/analysis/lap_sectors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pitwall {

namespace {

// The grid corners are looked for on: about every 0.5 m, at least 400 and at most 20 000 points.
int gridPoints(double length) {
  return std::clamp(static_cast<int>(std::ceil(length / 0.5)), 400, 20000);
}

// Periodic linear interpolation of the curvature at s.
double curvatureAt(const CurvatureProfile& c, double length, double s) {
  const auto upper = std::upper_bound(c.s.begin(), c.s.end(), s);
  const std::size_t n = c.s.size();
  const std::size_t j = static_cast<std::size_t>(upper - c.s.begin());
  const double s0 = j == 0 ? c.s.back() - length : c.s[j - 1];
  const double k0 = j == 0 ? c.kappa.back() : c.kappa[j - 1];
  const double s1 = j == n ? c.s.front() + length : c.s[j];
  const double k1 = j == n ? c.kappa.front() : c.kappa[j];
  return s1 > s0 ? k0 + (s - s0) / (s1 - s0) * (k1 - k0) : k0;
}

void checkProfile(const CurvatureProfile& c, double length) {
  if (!(length > 0.0) || !std::isfinite(length)) {
    throw std::invalid_argument("track length must be positive");
  }
  if (c.s.size() < 3 || c.s.size() != c.kappa.size()) {
    throw std::invalid_argument("the curvature profile needs at least 3 points, s and kappa alike");
  }
  for (std::size_t i = 0; i < c.s.size(); ++i) {
    if (!std::isfinite(c.s[i]) || !std::isfinite(c.kappa[i]) || c.s[i] < 0.0 || c.s[i] > length ||
        (i > 0 && c.s[i] <= c.s[i - 1])) {
      throw std::invalid_argument("curvature profile point " + std::to_string(i) +
                                  ": s must increase within [0, length] and kappa be finite");
    }
  }
}

// A stretch of grid points [first, last] (indices on an unrolled grid; last may pass the end).
struct Core {
  int first = 0;
  int last = 0;
  int sign = 1;
};

// Grid point i of an unrolled, periodic grid.
int wrapIndex(int i, int n) {
  return ((i % n) + n) % n;
}

}  // namespace

const char* toString(SectorKind kind) {
  switch (kind) {
    case SectorKind::Corner:
      return "corner";
    case SectorKind::Straight:
      return "straight";
    case SectorKind::User:
      return "user";
    case SectorKind::Equal:
      return "equal";
  }
  return "?";
}

CornerDetection cornerSectors(const CurvatureProfile& track, double length_m,
                              const PeriodicLap& reference, double lateral_grip_mps2) {
  checkProfile(track, length_m);
  const int n = gridPoints(length_m);
  const double h = length_m / n;
  std::vector<double> kappa(n), v(n);
  for (int i = 0; i < n; ++i) {
    kappa[i] = curvatureAt(track, length_m, i * h);
    v[i] = reference.vx(i * h);
  }
  CornerDetection out;
  out.top_speed_mps = *std::max_element(v.begin(), v.end());
  out.curvature_threshold_per_m = lateral_grip_mps2 / (out.top_speed_mps * out.top_speed_mps);
  const double threshold = out.curvature_threshold_per_m;
  const auto inCorner = [&](int i) { return std::abs(kappa[wrapIndex(i, n)]) >= threshold; };

  // The cores, scanned from a point outside every core so that none is cut by the scan's start.
  int origin = -1;
  for (int i = 0; i < n && origin < 0; ++i) {
    if (!inCorner(i)) origin = i;
  }
  std::vector<Core> cores;
  if (origin >= 0) {
    for (int i = origin; i < origin + n; ++i) {
      if (!inCorner(i)) continue;
      Core c{i, i, 1};
      double peak = 0.0;
      while (c.last + 1 < origin + n && inCorner(c.last + 1)) ++c.last;
      for (int j = c.first; j <= c.last; ++j) {
        if (std::abs(kappa[wrapIndex(j, n)]) > std::abs(peak)) peak = kappa[wrapIndex(j, n)];
      }
      c.sign = peak >= 0.0 ? 1 : -1;
      // A stretch within one grid step is a ripple of the centre line, not a corner.
      if (c.last > c.first) cores.push_back(c);
      i = c.last;
    }
  }
  const auto vAt = [&](int i) { return v[wrapIndex(i, n)]; };
  const auto slowest = [&](int first, int last) {
    int best = first;
    for (int j = first; j <= last; ++j) {
      if (vAt(j) < vAt(best)) best = j;
    }
    return best;
  };
  // Two cores of one direction are one corner when the car does not brake between them: it is
  // no slower in the second than it was anywhere between the two.
  constexpr double kBrakingMps = 0.5;
  constexpr double kMinStraightM = 5.0;
  std::vector<Core> corners;
  for (const Core& c : cores) {
    if (!corners.empty() && corners.back().sign == c.sign) {
      double fastest_between = 0.0;
      for (int j = corners.back().last; j <= c.first; ++j) {
        fastest_between = std::max(fastest_between, vAt(j));
      }
      if (vAt(slowest(c.first, c.last)) > fastest_between - kBrakingMps) {
        corners.back().last = c.last;
        continue;
      }
    }
    corners.push_back(c);
  }
  // The scan's last corner may also join its first across the origin.
  if (corners.size() > 1 && corners.front().sign == corners.back().sign) {
    Core& last = corners.back();
    const Core& first = corners.front();
    double fastest_between = 0.0;
    for (int j = last.last; j <= first.first + n; ++j)
      fastest_between = std::max(fastest_between, vAt(j));
    if (vAt(slowest(first.first, first.last)) > fastest_between - kBrakingMps) {
      last.last = first.last + n;
      corners.erase(corners.begin());
    }
  }
  // A bend the reference takes without slowing (a kink at full throttle) is no corner: its
  // slowest point is no slower than the fastest since the previous corner's end.
  {
    std::vector<Core> braked;
    const int count = static_cast<int>(corners.size());
    for (int k = 0; k < count; ++k) {
      const Core& c = corners[k];
      const int previous_end = k == 0 ? corners.back().last - n : corners[k - 1].last;
      double fastest = 0.0;
      for (int j = previous_end; j <= c.first; ++j) fastest = std::max(fastest, vAt(j));
      if (vAt(slowest(c.first, c.last)) <= fastest - kBrakingMps) braked.push_back(c);
    }
    corners = std::move(braked);
  }
  if (corners.empty()) {
    out.sectors.push_back({1, SectorKind::Straight, "lap", 0, 0.0, length_m});
    return out;
  }

  // Braking point, apex and exit of each corner on the unrolled grid.
  struct Extent {
    int brake, apex, exit;
  };
  std::vector<Extent> extents;
  const int count = static_cast<int>(corners.size());
  for (int k = 0; k < count; ++k) {
    const Core& c = corners[k];
    const int apex = slowest(c.first, c.last);
    // Back to the previous corner's end (one lap back for the first).
    const int previous_end = k == 0 ? corners.back().last - n : corners[k - 1].last;
    // The braking point: the latest point at the highest speed since then (a car held at its
    // top speed brakes at the end of it).
    double fastest = 0.0;
    for (int j = previous_end; j <= apex; ++j) fastest = std::max(fastest, vAt(j));
    int brake = apex;
    for (int j = previous_end; j <= apex; ++j) {
      if (vAt(j) >= fastest - 0.05) brake = j;
    }
    extents.push_back({std::min(brake, c.first), apex, std::max(c.last + 1, apex + 1)});
  }
  for (int k = 0; k < count; ++k) {
    const int next_brake = k + 1 < count ? extents[k + 1].brake : extents[0].brake + n;
    // A straight shorter than kMinStraightM is no straight: the corners meet at the braking
    // point.
    if (extents[k].exit > next_brake - static_cast<int>(std::ceil(kMinStraightM / h))) {
      extents[k].exit = std::max(next_brake, extents[k].apex + 1);
    }
  }
  // Corner numbers by where the corner is slowest, from the start line.
  std::vector<int> order(count);
  for (int k = 0; k < count; ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return wrapIndex(extents[a].apex, n) < wrapIndex(extents[b].apex, n);
  });
  std::vector<int> number(count);
  for (int r = 0; r < count; ++r) number[order[r]] = r + 1;

  // Pieces on the unrolled grid (corners and the straights after them), cut at the line.
  struct Piece {
    double s0, s1;
    SectorKind kind;
    int corner;    // Corner: its number
    int from, to;  // Straight: the corners before and after
  };
  std::vector<Piece> pieces;
  for (int k = 0; k < count; ++k) {
    const int next = (k + 1) % count;
    const int next_brake = k + 1 < count ? extents[next].brake : extents[0].brake + n;
    pieces.push_back(
        {extents[k].brake * h, extents[k].exit * h, SectorKind::Corner, number[k], 0, 0});
    if (next_brake > extents[k].exit) {
      pieces.push_back(
          {extents[k].exit * h, next_brake * h, SectorKind::Straight, 0, number[k], number[next]});
    }
  }
  std::vector<Piece> cut;
  for (const Piece& p : pieces) {
    const double lap = std::floor(p.s0 / length_m);
    const double s0 = p.s0 - lap * length_m;
    const double s1 = p.s1 - lap * length_m;
    if (s1 <= length_m + 1e-9) {
      cut.push_back({s0, std::min(s1, length_m), p.kind, p.corner, p.from, p.to});
    } else {
      cut.push_back({s0, length_m, p.kind, p.corner, p.from, 0});
      cut.push_back({0.0, s1 - length_m, p.kind, p.corner, 0, p.to});
    }
  }
  std::sort(cut.begin(), cut.end(), [](const Piece& a, const Piece& b) { return a.s0 < b.s0; });
  cut.front().s0 = 0.0;
  cut.back().s1 = length_m;
  for (std::size_t i = 0; i < cut.size(); ++i) {
    const Piece& p = cut[i];
    Sector sector;
    sector.number = static_cast<int>(i) + 1;
    sector.kind = p.kind;
    sector.s_start_m = p.s0;
    sector.s_end_m = i + 1 < cut.size() ? cut[i + 1].s0 : length_m;
    if (p.kind == SectorKind::Corner) {
      sector.corner = p.corner;
      sector.name = "T" + std::to_string(p.corner);
    } else {
      sector.name = (p.from ? "T" + std::to_string(p.from) : std::string("start")) + "-" +
                    (p.to ? "T" + std::to_string(p.to) : std::string("finish"));
    }
    out.sectors.push_back(std::move(sector));
  }
  return out;
}

std::vector<Sector> equalSectors(double length_m, int count) {
  if (count < 1 || count > 1000) throw std::invalid_argument("sectors must be from 1 to 1000");
  std::vector<Sector> out;
  for (int k = 0; k < count; ++k) {
    out.push_back({k + 1, SectorKind::Equal, "S" + std::to_string(k + 1), 0, length_m * k / count,
                   length_m * (k + 1) / count});
  }
  return out;
}

std::vector<Sector> userSectors(double length_m, const std::vector<double>& starts_m) {
  if (starts_m.size() > 999) throw std::invalid_argument("at most 999 sector starts");
  std::vector<double> bounds = {0.0};
  for (std::size_t i = 0; i < starts_m.size(); ++i) {
    const double s = starts_m[i];
    if (!std::isfinite(s) || s <= bounds.back() || s >= length_m) {
      throw std::invalid_argument("sector start " + std::to_string(i + 1) + " (" +
                                  std::to_string(s) + " m) must lie inside (0, " +
                                  std::to_string(length_m) + ") m, after the one before it");
    }
    bounds.push_back(s);
  }
  bounds.push_back(length_m);
  std::vector<Sector> out;
  for (std::size_t k = 0; k + 1 < bounds.size(); ++k) {
    const int number = static_cast<int>(k) + 1;
    out.push_back(
        {number, SectorKind::User, "S" + std::to_string(number), 0, bounds[k], bounds[k + 1]});
  }
  return out;
}

SectorTime sectorTime(const PeriodicLap& lap, const Sector& sector) {
  SectorTime t;
  const double start = sector.s_start_m <= 0.0 ? 0.0 : lap.time(sector.s_start_m);
  const double end = sector.s_end_m >= lap.length() ? lap.lapTime() : lap.time(sector.s_end_m);
  t.time_s = end - start;
  t.v_entry_mps = lap.vx(sector.s_start_m);
  t.v_exit_mps = lap.vx(sector.s_end_m);
  const auto [s_min, v_min] = lap.slowestBetween(sector.s_start_m, sector.s_end_m);
  t.s_min_m = s_min;
  t.v_min_mps = v_min;
  return t;
}

}  // namespace pitwall
