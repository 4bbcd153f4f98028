#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "clients/regress/regress_compare.hpp"
#include "clients/regress/regress_suite.hpp"

namespace pitwall::regress {

// JUnit XML: one testcase per case, a <failure> with every failure sentence.
void writeJUnit(const std::string& path, const Suite& suite, const std::vector<Verdict>& verdicts,
                const std::vector<CaseResult>& current);

// A self-contained HTML page: a table of verdicts and, per case, the lap time over the past
// runs (history, oldest to newest, then this run) against the baseline's tolerance band. With
// `server_url` (a run against a server), each regressed case whose baseline and new job ids are
// known links to the web page's comparison of the two race lines (SERVER/#compare=BASE,NEW).
void writeHtmlReport(const std::string& path, const Suite& suite,
                     const std::vector<Verdict>& verdicts, const std::vector<CaseResult>& current,
                     const RunRecord& baseline, const std::vector<RunRecord>& history,
                     const std::optional<std::string>& server_url = std::nullopt);

// The page's comparison view of two LTO jobs on `server_url`: "URL/#compare=A,B".
std::string compareLink(const std::string& server_url, std::int64_t baseline_job,
                        std::int64_t new_job);

}  // namespace pitwall::regress
