#pragma once

#include <optional>
#include <string>
#include <vector>

#include "clients/regress/regress_suite.hpp"

namespace pitwall::regress {

struct Verdict {
  std::string name;
  bool passed = true;
  std::vector<std::string> failures;  // one sentence each: what, by how much, the tolerance
  std::vector<std::string> notes;     // improvements, new cases
  std::string since;  // when the regression first appeared ("run #12, 2026-12-10T…")
};

// Compares each result with the baseline under the case's tolerances. `history` (newest
// first, may be empty) lets the verdict say since which run a regression has been there.
std::vector<Verdict> compare(const Suite& suite, const std::vector<CaseResult>& current,
                             const RunRecord& baseline, const std::vector<RunRecord>& history);

// How much a lap (LTO or closed loop) may grow over the baseline's `base_lap_s`.
double lapTimeAllowance(double base_lap_s, const Tolerances& tolerances);

// The failures of one result against the baseline (empty: within tolerance).
std::vector<std::string> failuresOf(const CaseResult& current, const CaseResult& baseline,
                                    const Tolerances& tolerances);

}  // namespace pitwall::regress
