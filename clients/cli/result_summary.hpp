#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace pitwall::cli {

// One line a person reads, beside the JSON a script reads: the same result summaries the
// local commands print and the server stores as a job's result.

// "lap 19.455 s, hermite-simpson, 1024 nodes after 2 refinements, 39 Ipopt iterations in
// 0.41 s (objective 19.489: the lap time plus the input-rate and slip regularisation)".
std::string ltoResultLine(const nlohmann::json& result);
// "completed 2 laps on the full plant: 19.981, 19.970 s (LTO 19.455 s: +2.7%, +2.6%); solve
// median 0.42 ms, p99 0.91 ms, max 1.9 ms, 0 deadline misses; largest edge excess 0.000 m".
std::string simResultLine(const nlohmann::json& result);
// The result's "sensitivities" as a text table, one parameter per line, as the JSON sorts them.
std::string sensitivityTable(const nlohmann::json& result);
// An identification (identificationJson, the "identification" of an identify job's result) as the
// table a person reads: "identified from N rows (M independent):", then per parameter the file's
// value, the identified one, the change and the 95% interval, then each channel's residual rms.
std::string identificationTable(const nlohmann::json& identification);
// A job as GET /v1/jobs/{id} gives it: "job 3 succeeded: <result line>", or its error.
std::string jobOutcomeLine(const nlohmann::json& job);

}  // namespace pitwall::cli
