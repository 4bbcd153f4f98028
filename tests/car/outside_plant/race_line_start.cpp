#include "tests/car/outside_plant/race_line_start.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace outside {

RaceLineStart readRaceLineStart(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open race line " + path);
  RaceLineStart out;
  std::vector<Point> points;
  std::vector<double> speed;
  std::vector<double> curvature;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] == '#') {
      const std::size_t at = line.find("lap time ");
      if (at != std::string::npos) out.lto_lap_s = std::atof(line.c_str() + at + 9);
      continue;
    }
    std::replace(line.begin(), line.end(), ';', ' ');
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    double s, x, y, psi, kappa, vx;
    if (!(fields >> s >> x >> y >> psi >> kappa >> vx)) {
      throw std::runtime_error(path + ":" + std::to_string(number) +
                               ": expected s; x; y; psi; kappa; vx; ax");
    }
    points.push_back({x, y});
    speed.push_back(vx);
    curvature.push_back(kappa);
  }
  if (points.size() < 10) throw std::runtime_error(path + ": fewer than 10 race-line rows");
  // TUM files repeat the first row at the end.
  if (std::hypot(points.back().x - points.front().x, points.back().y - points.front().y) < 1e-3) {
    points.pop_back();
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point& a = points[i];
    const Point& b = points[(i + 1) % points.size()];
    out.length += std::hypot(b.x - a.x, b.y - a.y);
  }
  out.position = points[0];
  const Point& next = points[1];
  const Point& prev = points.back();
  out.heading = std::atan2(next.y - prev.y, next.x - prev.x);
  out.speed = speed[0];
  out.curvature = curvature[0];
  out.points = std::move(points);
  return out;
}

double RaceLineStart::distanceTo(const Point& p) const {
  double best = INFINITY;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point& a = points[i];
    const Point& b = points[(i + 1) % points.size()];
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len2 = dx * dx + dy * dy;
    const double t =
        len2 > 0.0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy)));
  }
  return best;
}

}  // namespace outside
