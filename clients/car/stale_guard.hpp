#pragma once

// The stale rule (docs/car.md, "Stale states"). The guard keeps the newest message time it has
// seen (a high-water mark) and judges each new well-formed message against it:
//  - not newer than the newest (t <= newest): OutOfOrder, the state is older than one already used;
//  - newer by more than max_gap: Gap, the stream stalled and the last command was held too long;
//  - else Fresh (the very first message is always Fresh).
// Only a newer message moves the mark, so an old packet arriving late cannot drag it back and let
// a second old packet through. The rule uses message time only, no wall clock.

#include <optional>

namespace pitwall::car {

enum class Staleness { Fresh, OutOfOrder, Gap };

const char* toString(Staleness s);

class StaleGuard {
 public:
  // max_gap_s > 0: the largest allowed time step between consecutive messages [s].
  explicit StaleGuard(double max_gap_s) : max_gap_s_(max_gap_s) {}

  // Judges a message time (finite) and updates the mark. gap_s receives t - newest (0 for the
  // first message).
  Staleness check(double t, double& gap_s);
  Staleness check(double t) {
    double gap = 0.0;
    return check(t, gap);
  }

  std::optional<double> newest() const { return newest_; }
  double maxGap() const { return max_gap_s_; }

 private:
  double max_gap_s_;
  std::optional<double> newest_;
};

}  // namespace pitwall::car
