#pragma once

#include <iosfwd>
#include <string>

#include <nlohmann/json.hpp>

#include "solver/lto/lto_result.hpp"

namespace pitwall {

enum class RaceLineFormat { Tum, Csv, Json };

// "tum" | "csv" | "json"; throws std::invalid_argument naming the accepted values.
RaceLineFormat parseRaceLineFormat(const std::string& name);
const char* toString(RaceLineFormat format);

// TUM traj_race_cl.csv layout: "# s_m; x_m; y_m; psi_rad; kappa_radpm; vx_mps; ax_mps2",
// psi with 0 = north (+y) as TUM defines it, s along the driven line, last row repeats the first.
void writeTumRaceLine(std::ostream& out, const LtoResult& result);
// Every field of every node, one header line.
void writeFullCsvRaceLine(std::ostream& out, const LtoResult& result);
// Summary plus one object per node; throws std::domain_error on a non-finite value (nlohmann
// would silently write null).
nlohmann::json raceLineToJson(const LtoResult& result);
nlohmann::json ltoSummaryJson(const LtoResult& result);
// {"quantity": "lap_time_s", "regularization_removed": .., "compute_time_s": .., "parameters":
// [{"key", "unit", "value", "s_per_unit", "s_per_percent", "objective_s_per_unit"}, ..] largest
// effect first, "not_in_model": [keys]}: the summary's "sensitivities" when they were computed.
nlohmann::json sensitivitiesToJson(const LtoSensitivities& sensitivities);

void writeRaceLine(std::ostream& out, const LtoResult& result, RaceLineFormat format);

}  // namespace pitwall
