#include "solver/lto/multiplier_resampling.hpp"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <utility>

#include "solver/track/periodic_coordinate.hpp"

namespace pitwall {
namespace {

// Samples of one density around the loop, sorted in s within [0, length).
class PeriodicSamples {
 public:
  explicit PeriodicSamples(double length) : length_(length) {}

  void add(double s, double value) { samples_.emplace_back(wrapPeriodic(s, length_), value); }

  void sort() { std::sort(samples_.begin(), samples_.end()); }

  double at(double s) const {
    const std::size_t n = samples_.size();
    s = wrapPeriodic(s, length_);
    const auto after =
        std::upper_bound(samples_.begin(), samples_.end(), std::make_pair(s, -1e300));
    const std::size_t hi = static_cast<std::size_t>(after - samples_.begin()) % n;
    const std::size_t lo = (hi + n - 1) % n;
    double s_lo = samples_[lo].first;
    double s_hi = samples_[hi].first;
    if (s_lo > s) s_lo -= length_;  // wrapped below the first sample
    if (s_hi < s) s_hi += length_;  // wrapped past the last one
    const double gap = s_hi - s_lo;
    if (!(gap > 0.0)) return samples_[hi].second;
    const double t = (s - s_lo) / gap;
    return (1.0 - t) * samples_[lo].second + t * samples_[hi].second;
  }

 private:
  double length_;
  std::vector<std::pair<double, double>> samples_;
};

// The point of a defect block whose state enters with coefficient 1: the row's own variable.
int anchorPoint(const DefectBlock& block) {
  for (int t = 0; t < block.terms; ++t) {
    if (block.term[t].state_coeff == 1.0) return block.term[t].point;
  }
  throw std::logic_error("defect block without a unit state coefficient");
}

struct RowLayout {
  int defect_rows = 0;
  int rows_per_interval = 0;
};

RowLayout rowLayout(const SchemeTable& table, int inequalities) {
  const int defect_rows = table.defect_blocks * State::kSize;
  return {defect_rows, defect_rows + table.points_per_interval * inequalities};
}

}  // namespace

LtoMultipliers resampleMultipliers(const LtoGrid& from, const LtoMultipliers& m, const LtoGrid& to,
                                   int inequalities) {
  if (from.scheme != to.scheme) throw std::invalid_argument("multipliers across schemes");
  const SchemeTable& table = schemeTable(from.scheme);
  if (inequalities < 0 || inequalities > kMaxStageInequalities) {
    throw std::invalid_argument("inequality rows per point out of range");
  }
  const RowLayout rows = rowLayout(table, inequalities);
  const int ppi = table.points_per_interval;
  const auto from_n = static_cast<std::size_t>(from.pointCount()) * kStageVars;
  const auto from_m = static_cast<std::size_t>(from.intervalCount()) * rows.rows_per_interval;
  if (m.z_lower.size() != from_n || m.z_upper.size() != from_n || m.lambda.size() != from_m) {
    throw std::invalid_argument("multipliers do not match their grid");
  }

  // One density per bound multiplier of a variable, per inequality and per defect row of a state.
  std::vector<PeriodicSamples> lower(kStageVars, PeriodicSamples(from.length));
  std::vector<PeriodicSamples> upper(kStageVars, PeriodicSamples(from.length));
  std::vector<PeriodicSamples> inequality(inequalities, PeriodicSamples(from.length));
  std::vector<PeriodicSamples> defect(static_cast<std::size_t>(rows.defect_rows),
                                      PeriodicSamples(from.length));
  for (int p = 0; p < from.pointCount(); ++p) {
    const double w = from.time_weight[p];
    for (int i = 0; i < kStageVars; ++i) {
      lower[i].add(from.s[p], m.z_lower[p * kStageVars + i] / w);
      upper[i].add(from.s[p], m.z_upper[p * kStageVars + i] / w);
    }
  }
  auto defect_site = [&table, ppi](const LtoGrid& g, int k, int b) {
    const int anchor = anchorPoint(table.block[b]);
    const double ds = g.interval_ds[k];
    return std::make_pair(g.s[k * ppi] + ds * anchor / ppi, anchor == ppi ? 1.0 : ds);
  };
  for (int k = 0; k < from.intervalCount(); ++k) {
    const double* lk = m.lambda.data() + static_cast<std::size_t>(k) * rows.rows_per_interval;
    for (int b = 0; b < table.defect_blocks; ++b) {
      const auto [s, scale] = defect_site(from, k, b);
      for (int i = 0; i < State::kSize; ++i) {
        defect[b * State::kSize + i].add(s, lk[b * State::kSize + i] / scale);
      }
    }
    for (int j = 0; j < ppi; ++j) {
      const int p = k * ppi + j;
      for (int i = 0; i < inequalities; ++i) {
        inequality[i].add(from.s[p],
                          lk[rows.defect_rows + j * inequalities + i] / from.time_weight[p]);
      }
    }
  }
  for (auto* group : {&lower, &upper, &inequality, &defect}) {
    for (PeriodicSamples& samples : *group) samples.sort();
  }

  LtoMultipliers out;
  out.energy = m.energy;  // a whole-lap row: the same on any grid
  out.z_lower.resize(static_cast<std::size_t>(to.pointCount()) * kStageVars);
  out.z_upper.resize(out.z_lower.size());
  out.lambda.resize(static_cast<std::size_t>(to.intervalCount()) * rows.rows_per_interval);
  for (int p = 0; p < to.pointCount(); ++p) {
    const double w = to.time_weight[p];
    for (int i = 0; i < kStageVars; ++i) {
      out.z_lower[p * kStageVars + i] = w * lower[i].at(to.s[p]);
      out.z_upper[p * kStageVars + i] = w * upper[i].at(to.s[p]);
    }
  }
  for (int k = 0; k < to.intervalCount(); ++k) {
    double* lk = out.lambda.data() + static_cast<std::size_t>(k) * rows.rows_per_interval;
    for (int b = 0; b < table.defect_blocks; ++b) {
      const auto [s, scale] = defect_site(to, k, b);
      for (int i = 0; i < State::kSize; ++i) {
        lk[b * State::kSize + i] = scale * defect[b * State::kSize + i].at(s);
      }
    }
    for (int j = 0; j < ppi; ++j) {
      const int p = k * ppi + j;
      for (int i = 0; i < inequalities; ++i) {
        lk[rows.defect_rows + j * inequalities + i] = to.time_weight[p] * inequality[i].at(to.s[p]);
      }
    }
  }
  return out;
}

}  // namespace pitwall
