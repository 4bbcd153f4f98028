#include "solver/raceline/periodic_profile.hpp"
#include "solver/track/periodic_coordinate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace pitwall {
PeriodicProfile::PeriodicProfile(const std::vector<double>& s, const std::vector<double>& values,
                                 double period, double spacing)
    : period_(period) {
  if (s.empty() || s.size() != values.size() || !(period > 0.0) || !(spacing > 0.0)) {
    throw std::invalid_argument(
        "PeriodicProfile needs matching non-empty samples and a positive "
        "period and spacing");
  }
  std::vector<std::pair<double, double>> samples;
  samples.reserve(s.size() + 2);
  for (std::size_t i = 0; i < s.size(); ++i)
    samples.emplace_back(wrapPeriodic(s[i], period), values[i]);
  std::sort(samples.begin(), samples.end());
  // Periodic copies at both ends, so every grid point has a neighbour on each side.
  const auto first = samples.front(), last = samples.back();
  samples.insert(samples.begin(), {last.first - period, last.second});
  samples.emplace_back(first.first + period, first.second);

  const std::size_t cells =
      std::max<std::size_t>(16, static_cast<std::size_t>(std::lround(period / spacing)));
  spacing_ = period / static_cast<double>(cells);
  values_.resize(cells);
  std::size_t j = 0;
  for (std::size_t k = 0; k < cells; ++k) {
    const double sk = static_cast<double>(k) * spacing_;
    while (j + 2 < samples.size() && samples[j + 1].first <= sk) ++j;
    const auto& a = samples[j];
    const auto& b = samples[j + 1];
    const double t =
        b.first > a.first ? std::clamp((sk - a.first) / (b.first - a.first), 0.0, 1.0) : 0.0;
    values_[k] = a.second + t * (b.second - a.second);
  }
}

double PeriodicProfile::operator()(double s) const {
  const double u = wrapPeriodic(s, period_) / spacing_;
  std::size_t i = static_cast<std::size_t>(u);
  if (i >= values_.size()) i = values_.size() - 1;
  const std::size_t next = i + 1 == values_.size() ? 0 : i + 1;
  const double t = u - static_cast<double>(i);
  return values_[i] + t * (values_[next] - values_[i]);
}

}  // namespace pitwall
