#include "clients/car/stale_guard.hpp"

namespace pitwall::car {

const char* toString(Staleness s) {
  switch (s) {
    case Staleness::Fresh: return "fresh";
    case Staleness::OutOfOrder: return "out_of_order";
    case Staleness::Gap: return "gap";
  }
  return "?";
}

Staleness StaleGuard::check(double t, double& gap_s) {
  if (!newest_) {
    newest_ = t;
    gap_s = 0.0;
    return Staleness::Fresh;
  }
  gap_s = t - *newest_;
  if (!(t > *newest_)) return Staleness::OutOfOrder;
  newest_ = t;
  // 1 ns of slack so that a gap of exactly the limit, read from decimal text, passes.
  return gap_s > max_gap_s_ + 1e-9 ? Staleness::Gap : Staleness::Fresh;
}

}  // namespace pitwall::car
