#pragma once

#include <cmath>
#include <functional>
#include <sstream>
#include <string>

namespace pitwall::testing {

// Synthetic centre lines in the TUM CSV layout, one point per line after a one-line header, so
// point i is on line i + 2.
inline std::string centerlineCsv(int points, const std::function<void(int, double&, double&)>& xy,
                                 int nan_at_point = -1) {
  std::ostringstream out;
  out << "# x_m,y_m,w_tr_right_m,w_tr_left_m\n";
  for (int i = 0; i < points; ++i) {
    double x = 0, y = 0;
    xy(i, x, y);
    if (i == nan_at_point) {
      out << x << ",nan,2.0,2.0\n";
    } else {
      out << x << "," << y << ",2.0,2.0\n";
    }
  }
  return out.str();
}

constexpr double kPi = 3.14159265358979323846;

// A closed circle of radius 30 m: a valid (if dull) track.
inline std::string circleCsv(int nan_at_point = -1) {
  const int n = 80;
  return centerlineCsv(
      n,
      [n](int i, double& x, double& y) {
        const double a = 2 * kPi * i / n;
        x = 30 * std::cos(a);
        y = 30 * std::sin(a);
      },
      nan_at_point);
}

// A figure eight (lemniscate of Gerono, 40 m across): closed but crossing itself.
inline std::string figureEightCsv() {
  const int n = 120;
  return centerlineCsv(n, [n](int i, double& x, double& y) {
    const double t = 2 * kPi * (i + 0.5) / n;
    x = 40 * std::sin(t);
    y = 40 * std::sin(t) * std::cos(t);
  });
}

// A circle of `points` centre-line points, `length_m` around and `width_m` wide (TUM CSV),
// padded with comment lines to about `pad_to` bytes (the parser skips them).
inline std::string ringCsv(int points, double length_m, double width_m, std::size_t pad_to = 0) {
  std::ostringstream out;
  out.precision(10);
  out << "# x_m,y_m,w_tr_right_m,w_tr_left_m\n";
  const double radius = length_m / (2 * kPi);
  for (int i = 0; i < points; ++i) {
    const double a = 2 * kPi * i / points;
    out << radius * std::cos(a) << "," << radius * std::sin(a) << "," << width_m / 2 << ","
        << width_m / 2 << "\n";
  }
  std::string csv = out.str();
  const std::string comment = "# " + std::string(998, 'p') + "\n";
  while (csv.size() + comment.size() < pad_to) csv += comment;
  return csv;
}

// Half a circle: the last point is 60 m from the first.
inline std::string openArcCsv() {
  const int n = 40;
  return centerlineCsv(n, [n](int i, double& x, double& y) {
    const double a = kPi * i / (n - 1);
    x = 30 * std::cos(a);
    y = 30 * std::sin(a);
  });
}

}  // namespace pitwall::testing
