#include "tests/unit/kkt/random_lto_kkt.hpp"

#include <algorithm>

namespace pitwall::test {

Kkt randomLtoKkt(const LtoKktShape& s, double delta_c, std::mt19937& rng, Twist twist) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> positive(0.1, 10.0);
  const int dim = s.kktDimension();
  const int n = s.variables();
  const int md = s.inequalities();
  const int mc = s.equalities();
  const int lap = s.lap_inequalities;
  Kkt k;
  k.dense = Eigen::MatrixXd::Zero(dim, dim);
  int entry = 0;
  auto add = [&](int i, int j, double v) {
    // Alternate triangles, and split every third entry in two.
    const bool upper = (entry++ % 2) == 1;
    const int r = upper ? j : i;
    const int c = upper ? i : j;
    if (entry % 3 == 0) {
      k.rows.insert(k.rows.end(), {r + 1, r + 1});
      k.cols.insert(k.cols.end(), {c + 1, c + 1});
      k.values.insert(k.values.end(), {0.25 * v, 0.75 * v});
    } else {
      k.rows.push_back(r + 1);
      k.cols.push_back(c + 1);
      k.values.push_back(v);
    }
    k.dense(i, j) += v;
    if (i != j) k.dense(j, i) += v;
  };
  const int vpp = s.variables_per_point;
  const int last_points = (s.intervals - 1) * s.points_per_interval;
  auto flat = [&](int p, int v) { return twist.flat_last_var && p >= last_points && v == 0; };
  for (int p = 0; p < s.points; ++p) {
    for (int a = 0; a < vpp; ++a) {
      for (int b = 0; b <= a; ++b) add(p * vpp + a, p * vpp + b, flat(p, a) ? 0.0 : g(rng));
    }
  }
  std::vector<double> previous;
  for (int k2 = 0; k2 < s.intervals; ++k2) {
    for (int r = 0; r < s.defect_rows_per_interval; ++r) {
      const int row = n + md + lap + k2 * s.defect_rows_per_interval + r;
      const bool copy = k2 == 1 && r == twist.copied_row;
      std::vector<double> coefficients;
      for (int q = 0; q <= s.points_per_interval; ++q) {
        const int p = (k2 * s.points_per_interval + q) % s.points;
        for (int v = 0; v < vpp; ++v) {
          const double c = copy ? 0.3 * previous[coefficients.size()] : g(rng);
          coefficients.push_back(c);
          add(row, p * vpp + v, c);
        }
      }
      add(row, row, -delta_c);
      previous = coefficients;
    }
  }
  for (int j = 0; j < md; ++j) {
    const int slack = n + j;
    const int mult = n + md + lap + mc + j;
    const int p = j / s.inequalities_per_point;
    add(slack, slack, twist.slack_scale * positive(rng));
    add(mult, slack, -1.0);
    add(mult, mult, -delta_c);
    for (int v = 0; v < vpp; ++v) add(mult, p * vpp + v, flat(p, v) ? 0.0 : g(rng));
  }
  // A lap row meets the first two variables of every point (an energy budget meets the speed
  // and the throttle, not every variable).
  for (int j = 0; j < lap; ++j) {
    const int slack = n + md + j;
    const int mult = n + 2 * md + lap + mc + j;
    add(slack, slack, twist.slack_scale * positive(rng));
    add(mult, slack, -1.0);
    add(mult, mult, -delta_c);
    for (int p = 0; p < s.points; ++p) {
      for (int v = 0; v < std::min(2, vpp); ++v) add(mult, p * vpp + v, g(rng));
    }
  }
  return k;
}

LtoKktShape smallLtoShape(int intervals, int points_per_interval) {
  LtoKktShape s;
  s.intervals = intervals;
  s.points_per_interval = points_per_interval;
  s.points = intervals * points_per_interval;
  s.defect_rows_per_interval = 3 * points_per_interval;
  s.inequalities_per_point = 2;
  s.variables_per_point = 4;
  return s;
}

}  // namespace pitwall::test
