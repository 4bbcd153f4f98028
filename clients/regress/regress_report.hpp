#pragma once

#include <string>
#include <vector>

#include "clients/regress/regress_compare.hpp"
#include "clients/regress/regress_suite.hpp"

namespace pitwall::regress {

// JUnit XML: one testcase per case, a <failure> with every failure sentence.
void writeJUnit(const std::string& path, const Suite& suite, const std::vector<Verdict>& verdicts,
                const std::vector<CaseResult>& current);

// A self-contained HTML page: a table of verdicts and, per case, the lap time over the past
// runs (history, oldest to newest, then this run) against the baseline's tolerance band.
void writeHtmlReport(const std::string& path, const Suite& suite,
                     const std::vector<Verdict>& verdicts, const std::vector<CaseResult>& current,
                     const RunRecord& baseline, const std::vector<RunRecord>& history);

}  // namespace pitwall::regress
